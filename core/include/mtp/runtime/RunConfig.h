#pragma once
// Everything that defines one closed-loop run (chapter 6): path, command protocol, vision model,
// rates, latency, feedback source, predictor, stage errors, seed, controller and safety limits.
// A value type: the CLI, the GUI and the calibration build one and hand it to the runtime.

#include <array>
#include <cstdint>
#include <string>

#include "mtp/command/CommandProtocol.h"
#include "mtp/command/PathLimits.h"
#include "mtp/command/PathPlan.h"
#include "mtp/control/MotorModel.h"
#include "mtp/control/SmithPredictor.h"

namespace mtp {

/// Where the measurement comes from: ideal (truth at the control rate, no delay, Fig 6.15),
/// render (synthetic camera + the real estimator), model (truth + the estimator's noise).
enum class VisionMode { Ideal, Render, Model };
/// Position feedback of the loop: the vision measurement (MTP) or the axis encoders (conventional).
enum class FeedbackSource { Vision, Encoder };
/// Vision block threading: one thread reading the latest frame (LIFO, Fig 5.6) or a pool fed in
/// order (FIFO, Fig 5.5).
enum class VisionThreading { SingleLifo, PoolFifo };
/// How the runtime is paced: virtual clock (deterministic, as fast as possible), real threads on
/// the host's monotonic clock, or real threads on a drive's own control period (the loop runs on
/// the device's frames; missed ticks are counted, never replayed).
enum class Pacing { VirtualClock, RealTime, Device };

/// PID + lead-lag gains of one axis, in SI units of the loop (V per µm for X/Y, V per rad for θ).
struct AxisGains {
  double kp = 0.08;             ///< proportional gain, V/µm
  double tiS = 0.05;            ///< integral time, s (0 = no integral action)
  double tdS = 0.005;           ///< derivative time, s
  double derivFilterS = 0.002;  ///< derivative first-order filter, s
  double integralResetUm = 40;  ///< |error| above which the integrator is reset (ch. 6: 1 rad ≈ 40 µm)
  double leadS = 0.0;           ///< lead-lag LL(s) = (lead·s + 1)/(lag·s + 1) (eq. 6.15); both 0 = off
  double lagS = 0.0;
  double velocityFeedforward = 1.0;  ///< fraction of the path velocity fed forward (0 = none)
  bool operator==(const AxisGains&) const = default;
};

/// Controller parameters for X, Y, θ; may be changed while running (applied at a safe point).
struct ControllerParams {
  AxisGains x;
  AxisGains y;
  AxisGains theta{.kp = 20.0,
                  .tiS = 0.0,
                  .tdS = 0.0,
                  .derivFilterS = 0.002,
                  .integralResetUm = 1e9,
                  .leadS = 0,
                  .lagS = 0,
                  .velocityFeedforward = 1.0};
  double saturationV = 12.24;      ///< drive saturation, ±V (Fig 6.25)
  bool encoderAidedModel = false;  ///< eq. 6.14: model frozen while the encoder does not move (use with friction)
  bool operator==(const ControllerParams&) const = default;
};

/// The controller's model of the stage: Ĝ of the Smith predictor (eq. 5.12) per stage axis and its
/// low-speed variant (§ "Modeling and Operation at Low Speeds", Fig 6.22). Calibrations write it into
/// the profile (stage.x|y.arx, controller.friction_threshold_v; RunConfigProfile.h reads it back).
/// Fixed for a run. The simulated plant is not changed by it (that is the simulation's truth).
struct PredictorModel {
  ArxParams x;  ///< ARX(2,1) eq. 5.8 at its own dtS (eq. 5.10 by default); other periods via eq. 5.9
  ArxParams y;
  PredictorVariant variant = PredictorVariant::Linear;  ///< ControllerParams::encoderAidedModel overrides
  double frictionThresholdV = 1.25;                     ///< V_th of the FrictionThreshold variant, V
  bool operator==(const PredictorModel&) const = default;
};

/// Safety limits; a violation stops the run (drive to zero) and names the fault.
struct SafetyLimits {
  double followingErrorUm = 1000;  ///< |feedback − command| allowed, µm (0 = off)
  double visionLossS = 0.5;        ///< no valid estimate for this long → stop (0 = off); scaled up
                                   ///< automatically to ≥ 3 vision periods + latency
  double visionLossUm = 100;       ///< encoder travel since the last valid estimate → stop, µm (0 = off);
                                   ///< raised automatically to the path's peak speed over 2 vision
                                   ///< periods + latency (the travel between two good frames)
  double visionEncoderUm = 500;    ///< |axis position from vision − encoder| allowed, µm (0 = off);
                                   ///< covers the stage's geometric errors with a wide margin
  PathLimits path;                 ///< travel / speed / acceleration, checked before the run and
                                   ///< travel enforced during it (also paused, jogging, e-stopped)
  int maxMissedTicks = 100;        ///< consecutive control periods missed (late wake-ups, no device
                                   ///< frame) that fault the run as "overrun" (0 = off)
  bool operator==(const SafetyLimits&) const = default;
};

/// One run. Rates in Hz, times in s.
struct RunConfig {
  PathPlan path;  ///< desired stage path (relative to the start)
  CommandProtocol protocol = CommandProtocol::Hybrid;
  VisionMode vision = VisionMode::Model;
  double visionHz = 60.0;     ///< f_V.B.
  double latencyS = 0.0167;   ///< exposure mid-time → measurement available
  double targetHz = 0.0;      ///< f_T.P.; 0 = 0.95·f_V.B. (eq. 6.12)
  double controlHz = 1000.0;  ///< f_c
  FeedbackSource feedback = FeedbackSource::Vision;
  bool predictor = true;         ///< Smith predictor (eq. 5.12) on/off
  bool geometricErrors = false;  ///< simulated stage has its geometric errors
  VisionThreading threading = VisionThreading::SingleLifo;
  int visionThreads = 1;  ///< pool size for PoolFifo
  std::uint64_t seed = 1;
  Pacing pacing = Pacing::VirtualClock;
  ControllerParams controller;
  PredictorModel model;  ///< the controller's plant model Ĝ (calibrated)
  SafetyLimits safety;
  double settleS = 0.3;           ///< after the path's end: time allowed to settle before completion
  double maxDurationS = 0.0;      ///< hard stop on simulated time; 0 = automatic (generous)
  double modelNoiseUm = 0.35;     ///< σ of the measurement noise for VisionMode::Model, µm
  double modelNoiseRad = 2e-5;    ///< σ of θ noise for VisionMode::Model, rad
  double visionFailAfterS = 0.0;  ///< fault injection (simulation): no valid estimate from this
                                  ///< run time on (0 = never), for watchdog tests
  std::string cameraSource;       ///< hardware camera for render vision (hw/CameraSource.h:
                                  ///< device index, URL, video file, frame folder); "" = the
                                  ///< synthetic camera. RunSession opens it; the stage stays simulated.
  double cameraExposureS = 0.0;   ///< that camera's exposure time, s (mid-exposure stamp)
  bool operator==(const RunConfig&) const = default;
};

/// "hybrid" / "digital-code" etc. (the CLI spellings).
/// f_V.B. the loop gets: the control rate for ideal vision, else visionHz, and with one LIFO vision
/// thread behind a latency at most 1/latency (one frame in flight), Hz.
double visionBlockRateHz(const RunConfig& c);
/// f_T.P.: targetHz when set, else 0.95·f_V.B. (eq. 6.12) capped at 100 Hz, Hz.
double targetPatternRateHz(const RunConfig& c);

std::string toString(CommandProtocol p);
std::string toString(VisionMode v);
std::string toString(FeedbackSource f);

}  // namespace mtp
