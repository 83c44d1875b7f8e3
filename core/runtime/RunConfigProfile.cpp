#include "mtp/runtime/RunConfigProfile.h"

namespace mtp {
namespace {

template <typename T>
void take(const std::optional<T>& v, T& into) {
  if (v) into = *v;
}

void applyGains(const AxisGainsSection& p, AxisGains& g) {
  take(p.kp, g.kp);
  take(p.tiS, g.tiS);
  take(p.tdS, g.tdS);
  take(p.derivativeFilterS, g.derivFilterS);
  take(p.integralResetUm, g.integralResetUm);
  take(p.leadS, g.leadS);
  take(p.lagS, g.lagS);
  take(p.velocityFeedforward, g.velocityFeedforward);
}

}  // namespace

RunConfig applyProfile(const Setup& setup, RunConfig cfg) {
  const ControllerSection& c = setup.controller;
  take(c.saturationV, cfg.controller.saturationV);
  take(c.encoderAidedModel, cfg.controller.encoderAidedModel);
  applyGains(c.axis[0], cfg.controller.x);
  applyGains(c.axis[1], cfg.controller.y);
  applyGains(c.axis[2], cfg.controller.theta);
  // The controller's model Ĝ (calibrated by sysid and friction, see the header).
  take(setup.stage.arx[0], cfg.model.x);
  take(setup.stage.arx[1], cfg.model.y);
  take(c.frictionThresholdV, cfg.model.frictionThresholdV);
  // The variant is a controller choice, not implied by a calibrated threshold: against the
  // simulated plant (no friction) the threshold model holds x̂ while the table moves (hysteresis
  // path, model vision: max deviation 1.07 → 17.2 µm), and the dissertation found it insufficient
  // on its own (Fig 6.22).
  if (c.predictorModel) {
    cfg.model.variant = *c.predictorModel;
    // encoder_aided_model stays the switch the loop reads; predictor_model sets or clears it.
    cfg.controller.encoderAidedModel = *c.predictorModel == PredictorVariant::EncoderAided;
  } else if (cfg.controller.encoderAidedModel) {
    cfg.model.variant = PredictorVariant::EncoderAided;
  } else if (cfg.model.variant != PredictorVariant::FrictionThreshold) {
    cfg.model.variant = PredictorVariant::Linear;
  }
  const SafetySection& s = setup.safety;
  take(s.followingErrorUm, cfg.safety.followingErrorUm);
  take(s.visionLossS, cfg.safety.visionLossS);
  take(s.visionLossUm, cfg.safety.visionLossUm);
  take(s.visionEncoderUm, cfg.safety.visionEncoderUm);
  take(s.travelXUm, cfg.safety.path.travelXUm);
  take(s.travelYUm, cfg.safety.path.travelYUm);
  take(s.maxSpeedUmS, cfg.safety.path.maxSpeedUmS);
  take(s.maxAccelUmS2, cfg.safety.path.maxAccelUmS2);
  return cfg;
}

}  // namespace mtp
