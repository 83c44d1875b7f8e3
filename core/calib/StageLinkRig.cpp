#include "mtp/calib/StageLinkRig.h"

namespace mtp {

StageLinkRig::StageLinkRig(std::shared_ptr<StageLinkDriver> driver, const Setup& setup, const SimulationTruth& truth)
    : setup_(setup) {
  const double periodS = static_cast<double>(driver->periodNs()) * 1e-9;
  SimulationTruth t = truth;
  t.controlPeriodS = periodS;
  bench_ = StageLinkBench::over(std::move(driver), setup_, t, setup_.target);
  rig_ = std::make_unique<CalibrationRig>(setup_, bench_->bench(), RigPacing::RealTime, periodS);
  rig_->setLayoutHook([this](const TargetLayout& l) -> Status {
    bench_->simulation().lcd().setLayout(l);
    return Ok{};
  });
}

StageLinkRig::~StageLinkRig() {
  if (rig_) rig_->stop();
}

}  // namespace mtp
