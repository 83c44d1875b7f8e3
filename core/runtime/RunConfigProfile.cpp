#include "mtp/runtime/RunConfigProfile.h"

#include <cmath>

#include "mtp/io/JsonFields.h"

namespace mtp {
namespace {

// "stage.<axis>.arx": {"a1", "a2", "b0", "dt_s"} as the sysid calibration writes it (eq. 5.8:
// a1, a2 dimensionless, b0 in rad/V per sample, dt_s in s). Absent keys keep `model`'s value. The
// model must be the motor of eq. 5.9 (α, β > 0): 0 < a2 < 1 and b0 > 0; a1 ≈ −1 − a2 is not
// enforced (a fitted a1 is free) but must lie in [−3, 0].
void readArx(const JsonFields& stage, const std::string& axis, ArxParams& model) {
  if (!stage.has(axis)) return;
  const JsonFields a = stage.object(axis);
  if (!a.has("arx")) return;
  const JsonFields arx = a.object("arx");
  ArxParams m = model;
  m.a1 = arx.inRange("a1", -3.0, 0.0, m.a1);
  m.a2 = arx.number("a2", m.a2);
  if (!(m.a2 > 0 && m.a2 < 1))
    throw ConfigError(arx.keyPath("a2"), "must lie in (0, 1) for a motor model (eq. 5.9: a2 = 1/(1 + αΔt)), found " +
                                             std::to_string(m.a2));
  m.b0 = arx.positive("b0", m.b0);
  m.dtS = arx.inRange("dt_s", 1e-6, 1.0, m.dtS);
  model = m;
}

void readGains(const JsonFields& c, const std::string& key, AxisGains& g) {
  if (!c.has(key)) return;
  const JsonFields a = c.object(key);
  g.kp = a.number("kp", g.kp);
  g.tiS = a.inRange("ti_s", 0, 1e6, g.tiS);
  g.tdS = a.inRange("td_s", 0, 1e6, g.tdS);
  g.derivFilterS = a.inRange("derivative_filter_s", 0, 10, g.derivFilterS);
  g.integralResetUm = a.inRange("integral_reset_um", 0, 1e12, g.integralResetUm);
  g.leadS = a.inRange("lead_s", 0, 1e3, g.leadS);
  g.lagS = a.inRange("lag_s", 0, 1e3, g.lagS);
  g.velocityFeedforward = a.inRange("velocity_feedforward", 0, 2, g.velocityFeedforward);
}

}  // namespace

RunConfig applyProfile(const Setup& setup, RunConfig cfg) {
  const JsonFields root(setup.document, "");
  const JsonFields c = root.object("controller", true);
  cfg.controller.saturationV = c.positive("saturation_v", cfg.controller.saturationV);
  cfg.controller.encoderAidedModel = c.boolean("encoder_aided_model", cfg.controller.encoderAidedModel);
  readGains(c, "x", cfg.controller.x);
  readGains(c, "y", cfg.controller.y);
  readGains(c, "theta", cfg.controller.theta);
  // The controller's model Ĝ (calibrated by sysid and friction, see the header).
  const JsonFields stage = root.object("stage", true);
  readArx(stage, "x", cfg.model.x);
  readArx(stage, "y", cfg.model.y);
  if (c.has("friction_threshold_v")) {
    const double v = c.number("friction_threshold_v");
    if (!(v > 0 && v < cfg.controller.saturationV))
      throw ConfigError(c.keyPath("friction_threshold_v"),
                        "must lie in (0, saturation_v = " + std::to_string(cfg.controller.saturationV) + ") V, found " +
                            std::to_string(v));
    cfg.model.frictionThresholdV = v;
  }
  // The variant is a controller choice, not implied by a calibrated threshold: against the
  // simulated plant (no friction) the threshold model holds x̂ while the table moves (hysteresis
  // path, model vision: max deviation 1.07 → 17.2 µm), and the dissertation found it insufficient
  // on its own (Fig 6.22).
  const std::string variant = c.choice("predictor_model", {"linear", "friction_threshold", "encoder_aided"},
                                       cfg.controller.encoderAidedModel                           ? "encoder_aided"
                                       : cfg.model.variant == PredictorVariant::FrictionThreshold ? "friction_threshold"
                                                                                                  : "linear");
  cfg.model.variant = variant == "friction_threshold" ? PredictorVariant::FrictionThreshold
                      : variant == "encoder_aided"    ? PredictorVariant::EncoderAided
                                                      : PredictorVariant::Linear;
  // encoder_aided_model stays the switch the loop reads; predictor_model may set or clear it.
  if (c.has("predictor_model")) cfg.controller.encoderAidedModel = variant == "encoder_aided";
  const JsonFields s = root.object("safety", true);
  cfg.safety.followingErrorUm = s.inRange("following_error_um", 0, 1e9, cfg.safety.followingErrorUm);
  cfg.safety.visionLossS = s.inRange("vision_loss_s", 0, 1e6, cfg.safety.visionLossS);
  cfg.safety.visionEncoderUm = s.inRange("vision_encoder_um", 0, 1e9, cfg.safety.visionEncoderUm);
  cfg.safety.path.travelXUm = s.positive("travel_x_um", cfg.safety.path.travelXUm);
  cfg.safety.path.travelYUm = s.positive("travel_y_um", cfg.safety.path.travelYUm);
  cfg.safety.path.maxSpeedUmS = s.positive("max_speed_um_s", cfg.safety.path.maxSpeedUmS);
  cfg.safety.path.maxAccelUmS2 = s.positive("max_accel_um_s2", cfg.safety.path.maxAccelUmS2);
  return cfg;
}

}  // namespace mtp
