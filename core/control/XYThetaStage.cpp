// The simulated XYθ_Z stage.
#include "mtp/control/XYThetaStage.h"

namespace mtp {

AxisPlantParams XYThetaStageParams::defaultThetaAxis() {
  AxisPlantParams p;
  p.outputPerRad = 0.01;
  return p;
}

XYThetaStage::XYThetaStage(const XYThetaStageParams& params)
    : params_(params), x_(params.x), y_(params.y), theta_(params.theta) {}

void XYThetaStage::reset(const Pose2& nominal) {
  x_.reset(nominal.x / params_.x.outputPerRad);
  y_.reset(nominal.y / params_.y.outputPerRad);
  theta_.reset(nominal.theta / params_.theta.outputPerRad);
  timeS_ = 0.0;
}

Pose2 XYThetaStage::step(const StageVolts& volts) {
  x_.step(volts.x);
  y_.step(volts.y);
  theta_.step(volts.theta);
  timeS_ += params_.x.dtS;
  return truePose();
}

Pose2 XYThetaStage::nominalPose() const { return {x_.position(), y_.position(), theta_.position()}; }

Pose2 XYThetaStage::truePose() const {
  const Eigen::Vector2d p = applyGeometricErrors(params_.errors, x_.position(), y_.position(), timeS_);
  return {p.x(), p.y(), theta_.position()};
}

Pose2 XYThetaStage::encoderPose() const {
  return {x_.encoderPosition(), y_.encoderPosition(), theta_.encoderPosition()};
}

std::array<std::int64_t, 3> XYThetaStage::encoderCounts() const {
  return {x_.encoderCounts(), y_.encoderCounts(), theta_.encoderCounts()};
}

}  // namespace mtp
