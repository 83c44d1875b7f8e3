#include "mtp/calib/SimulatedRig.h"

namespace mtp {

SimulatedRig::SimulatedRig(const Setup& setup, const SimulationTruth& truth) : setup_(setup) {
  bench_ = std::make_unique<SimulatedBench>(setup_, truth);
  rig_ = std::make_unique<CalibrationRig>(setup_, bench_->bench(), RigPacing::Simulated, truth.controlPeriodS);
  rig_->setLayoutHook([this](const TargetLayout& l) -> Status {
    bench_->lcd().setLayout(l);
    return Ok{};
  });
}

SimulatedRig::~SimulatedRig() = default;

const XYThetaStage& SimulatedRig::plant() const { return bench_->stage().plant(); }
const XYThetaStageParams& SimulatedRig::stageParams() const { return bench_->stage().plant().params(); }

Eigen::Vector2d SimulatedRig::trueRotationAxisPx() const {
  return setup_.camera.principalPoint() + bench_->truth().rotationAxisOffsetPx;
}

}  // namespace mtp
