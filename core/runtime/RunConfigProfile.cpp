#include "mtp/runtime/RunConfigProfile.h"

#include "mtp/io/JsonFields.h"

namespace mtp {
namespace {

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
  const JsonFields s = root.object("safety", true);
  cfg.safety.followingErrorUm = s.inRange("following_error_um", 0, 1e9, cfg.safety.followingErrorUm);
  cfg.safety.visionLossS = s.inRange("vision_loss_s", 0, 1e6, cfg.safety.visionLossS);
  cfg.safety.path.travelXUm = s.positive("travel_x_um", cfg.safety.path.travelXUm);
  cfg.safety.path.travelYUm = s.positive("travel_y_um", cfg.safety.path.travelYUm);
  cfg.safety.path.maxSpeedUmS = s.positive("max_speed_um_s", cfg.safety.path.maxSpeedUmS);
  cfg.safety.path.maxAccelUmS2 = s.positive("max_accel_um_s2", cfg.safety.path.maxAccelUmS2);
  return cfg;
}

}  // namespace mtp
