#include "mtp/runtime/AxisLoop.h"
#include "mtp/runtime/RuntimeErrc.h"

#include <algorithm>
#include <cmath>

namespace mtp {
Status AxisLoop::validate(const AxisGains& g, double saturationV, double dtS) {
  auto finite = [](double v) { return std::isfinite(v); };
  if (!(saturationV > 0) || !finite(saturationV))
    return Status::fail(RuntimeErrc::BadConfig, "controller saturation must be > 0 V and finite");
  if (!(g.kp >= 0) || !finite(g.kp))
    return Status::fail(RuntimeErrc::BadConfig, "controller kp must be >= 0 and finite");
  if (!(g.tiS >= 0) || !finite(g.tiS))
    return Status::fail(RuntimeErrc::BadConfig, "controller ti_s must be >= 0 and finite");
  if (!(g.tdS >= 0) || !finite(g.tdS))
    return Status::fail(RuntimeErrc::BadConfig, "controller td_s must be >= 0 and finite");
  if (!(g.derivFilterS >= 0) || !finite(g.derivFilterS))
    return Status::fail(RuntimeErrc::BadConfig, "controller deriv_filter_s must be >= 0 and finite");
  if (!(g.integralResetUm >= 0))
    return Status::fail(RuntimeErrc::BadConfig, "controller integral_reset_um must be >= 0");
  if (!(g.leadS >= 0) || !(g.lagS >= 0) || !finite(g.leadS) || !finite(g.lagS))
    return Status::fail(RuntimeErrc::BadConfig, "controller lead_s / lag_s must be >= 0 and finite");
  if (!finite(g.velocityFeedforward))
    return Status::fail(RuntimeErrc::BadConfig, "controller velocity_feedforward must be finite");
  if (Status s = AxisLoop::pidParams(g, saturationV, dtS).validate(); !s.ok())
    return Status::fail(RuntimeErrc::BadConfig, s.error().message);
  return Ok{};
}

PidParams AxisLoop::pidParams(const AxisGains& g, double sat, double dt) {
  PidParams p;
  p.kp = g.kp;
  p.ki = g.tiS > 0 ? g.kp / g.tiS : 0.0;
  p.kd = g.kp * g.tdS;
  p.derivativeFilterTauS = g.derivFilterS;
  p.outputLimitV = sat;
  p.integratorLimitV = sat;
  p.resetThreshold = g.integralResetUm;
  p.dtS = dt;
  return p;
}

AxisLoop::AxisLoop(const AxisGains& gains, double saturationV, double dtS, double speedPerVolt,
                   const SmithPredictorParams& predictor)
    : gains_(gains),
      saturationV_(saturationV),
      dtS_(dtS),
      speedPerVolt_(speedPerVolt),
      pid_(pidParams(gains, saturationV, dtS)),
      leadLag_(LeadLagParams{1.0, gains.leadS, gains.lagS, dtS}),
      useLeadLag_(gains.leadS > 0 || gains.lagS > 0),
      predictor_(predictor) {}

Result<AxisLoop> AxisLoop::create(const AxisGains& gains, double saturationV, double dtS, double speedPerVolt,
                                  const SmithPredictorParams& predictor) {
  if (!(dtS > 0) || !std::isfinite(dtS)) return Error{RuntimeErrc::BadConfig, "control period must be > 0"};
  if (Status s = validate(gains, saturationV, dtS); !s.ok()) return s.error();
  if (!(speedPerVolt > 0) || !std::isfinite(speedPerVolt))
    return Error{RuntimeErrc::BadConfig, "the controller's plant model gives no speed per volt (check stage.*.arx)"};
  try {
    return AxisLoop(gains, saturationV, dtS, speedPerVolt, predictor);
  } catch (const std::exception& e) {  // the predictor's own checks (configuration time)
    return Error{RuntimeErrc::BadConfig, e.what()};
  }
}

Status AxisLoop::setGains(const AxisGains& gains, double saturationV) {
  if (Status s = validate(gains, saturationV, dtS_); !s.ok()) return s;
  // Both validated above: neither call can refuse now.
  (void)pid_.setParams(pidParams(gains, saturationV, dtS_));
  (void)leadLag_.setParams(LeadLagParams{1.0, gains.leadS, gains.lagS, dtS_});
  useLeadLag_ = gains.leadS > 0 || gains.lagS > 0;
  gains_ = gains;
  saturationV_ = saturationV;
  return Ok{};
}

double AxisLoop::step(double errorUnits, double pathVelocity) {
  double u = pid_.step(errorUnits);
  if (useLeadLag_) u = leadLag_.step(u);
  u += gains_.velocityFeedforward * pathVelocity / speedPerVolt_;
  if (!std::isfinite(u)) u = 0.0;
  return std::clamp(u, -saturationV_, saturationV_);
}

}  // namespace mtp
