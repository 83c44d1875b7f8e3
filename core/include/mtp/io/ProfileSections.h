#pragma once
// The run-related sections of a profile as typed values (ProfileCodec reads and writes them; the
// runtime maps them onto a RunConfig, runtime/RunConfigProfile.h). A key the profile does not give
// is std::nullopt: whoever uses the value applies its own default (RunConfig's, the rig's), and
// writing the profile back does not add keys that were not there.
//   "stage": {"x"|"y": {"arx": {"a1", "a2", "b0", "dt_s"}},           eq. 5.8
//             "geometric_errors": {StageGeometricErrors keys, see below},
//             "encoder_counts_per_rev"}
//   "controller": {"saturation_v", "encoder_aided_model", "friction_threshold_v",
//                  "predictor_model": "linear" | "friction_threshold" | "encoder_aided",
//                  "x"|"y"|"theta": {"kp", "ti_s", "td_s", "derivative_filter_s", "integral_reset_um",
//                                     "lead_s", "lag_s", "velocity_feedforward"}}
//   "safety": {"following_error_um", "vision_loss_s", "vision_loss_um", "vision_encoder_um" (0 = off),
//              "travel_x_um", "travel_y_um", "max_speed_um_s", "max_accel_um_s2"}
// Units: V, µm, s, rad; gains in V/µm (x, y) and V/rad (theta).

#include <array>
#include <optional>

#include "mtp/control/MotorModel.h"
#include "mtp/control/SmithPredictor.h"
#include "mtp/control/StageGeometricErrors.h"

namespace mtp {

/// "stage": the stage's motor models, geometric errors and encoder resolution.
struct StageSection {
  /// stage.x|y.arx: the identified motor (sysid calibration); sub-keys the profile leaves out are
  /// ArxParams{}'s (eq. 5.10). The model is stable up to rounding: both poles |z| ≤ 1 + 1e-3.
  std::array<std::optional<ArxParams>, 2> arx;
  /// stage.geometric_errors ("pitch_amplitude_x_um", "pitch_amplitude_y_um", "pitch_period_um",
  /// "pitch_phase_rad", "cumulative_x_ppm", "cumulative_y_ppm", "squareness_rad",
  /// "thermal_drift_x_um", "thermal_drift_y_um", "thermal_time_constant_s"); sub-keys left out are
  /// StageGeometricErrors{}'s (no such error).
  std::optional<StageGeometricErrors> geometricErrors;
  /// stage.encoder_counts_per_rev: encoder counts per motor revolution.
  std::optional<double> encoderCountsPerRev;
  bool operator==(const StageSection&) const = default;
};

/// controller.x|y|theta: PID + lead-lag gains of one axis (RunConfig.h AxisGains).
struct AxisGainsSection {
  std::optional<double> kp;                   ///< V/µm (V/rad for theta), [0, 1000]
  std::optional<double> tiS;                  ///< integral time, s (0 = none)
  std::optional<double> tdS;                  ///< derivative time, s
  std::optional<double> derivativeFilterS;    ///< derivative filter, s
  std::optional<double> integralResetUm;      ///< integrator reset threshold, µm
  std::optional<double> leadS;                ///< lead-lag lead, s
  std::optional<double> lagS;                 ///< lead-lag lag, s
  std::optional<double> velocityFeedforward;  ///< fraction of the path velocity, [0, 2]
  bool operator==(const AxisGainsSection&) const = default;
};

/// "controller": gains, saturation and the predictor's variant (§ "Modeling and Operation at Low
/// Speeds"; the friction threshold is written by the friction calibration).
struct ControllerSection {
  std::optional<double> saturationV;  ///< drive saturation ±V, (0, 100]
  std::optional<bool> encoderAidedModel;
  std::optional<double> frictionThresholdV;  ///< V_th, in (0, saturation_v) (default saturation 12.24 V)
  std::optional<PredictorVariant> predictorModel;
  std::array<AxisGainsSection, 3> axis;  ///< x, y, theta
  bool operator==(const ControllerSection&) const = default;
};

/// "safety": limits that stop a run or a calibration (RunConfig.h SafetyLimits, PathLimits).
struct SafetySection {
  std::optional<double> followingErrorUm;  ///< µm, 0 = off
  std::optional<double> visionLossS;       ///< s, 0 = off
  std::optional<double> visionLossUm;      ///< µm moved blind (encoders) since the last valid frame, 0 = off
  std::optional<double> visionEncoderUm;   ///< µm, 0 = off
  std::optional<double> travelXUm;         ///< |x| from the start, µm
  std::optional<double> travelYUm;
  std::optional<double> maxSpeedUmS;   ///< per axis, µm/s
  std::optional<double> maxAccelUmS2;  ///< per axis, µm/s²
  bool operator==(const SafetySection&) const = default;
};

}  // namespace mtp
