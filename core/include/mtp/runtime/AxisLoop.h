#pragma once
// One axis of the control role (Fig 6.1, § "Control Loop"): PID (+ lead-lag, eq. 6.15), velocity
// feed-forward of the path speed through the controller's model (steady-state speed per volt of
// Ĝ), saturation, and the Smith predictor (eq. 5.12) that supplies the feedback between frames.
// A value-type block with a fixed period: step() never allocates or throws; setGains() validates
// and keeps the integrator and filter memory (bumpless at a tick boundary).
// Units: error in the axis unit (µm for X/Y, rad for θ), volts out.

#include "mtp/base/Result.h"
#include "mtp/control/LeadLag.h"
#include "mtp/control/Pid.h"
#include "mtp/control/SmithPredictor.h"
#include "mtp/runtime/RunConfig.h"

namespace mtp {

/// One controlled axis.
class AxisLoop {
 public:
  /// Validates `gains` (error RuntimeErrc::BadConfig naming the gain) and builds the axis. `speedPerVolt`:
  /// the model's steady-state axis speed per volt (µm/s/V or rad/s/V), for the feed-forward.
  static Result<AxisLoop> create(const AxisGains& gains, double saturationV, double dtS, double speedPerVolt,
                                 const SmithPredictorParams& predictor);

  /// New gains at a tick boundary (integrator kept, clamped to the new limits). Refuses, leaving
  /// the axis unchanged, gains that are not finite or out of range.
  Status setGains(const AxisGains& gains, double saturationV);
  /// One tick: volts for control error `errorUnits` and the path velocity `pathVelocity` (axis
  /// unit per s), clamped to ±saturation.
  double step(double errorUnits, double pathVelocity);
  /// Feedback without a predictor: the latest measured axis position (zero-order hold).
  double held() const { return held_; }
  void setHeld(double position) { held_ = position; }
  SmithPredictor& predictor() { return predictor_; }
  const SmithPredictor& predictor() const { return predictor_; }
  const AxisGains& gains() const { return gains_; }
  double integralV() const { return pid_.integralV(); }

  /// Ok, or RuntimeErrc::BadConfig naming the gain that is not finite or out of range (what create() and
  /// setGains() refuse); builds nothing.
  static Status validate(const AxisGains& gains, double saturationV, double dtS);
  /// PID parameters of `gains` at `dtS` (kp, ki = kp/Ti, kd = kp·Td, reset threshold).
  static PidParams pidParams(const AxisGains& gains, double saturationV, double dtS);

 private:
  AxisLoop(const AxisGains& gains, double saturationV, double dtS, double speedPerVolt,
           const SmithPredictorParams& predictor);

  AxisGains gains_;
  double saturationV_;
  double dtS_;
  double speedPerVolt_;
  Pid pid_;
  LeadLag leadLag_;
  bool useLeadLag_ = false;
  SmithPredictor predictor_;
  double held_ = 0;
};

}  // namespace mtp
