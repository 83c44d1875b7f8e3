#include "mtp/hw/SimulatedStageDriver.h"

#include <cmath>

namespace mtp {

SimulatedStageDriver::SimulatedStageDriver(const XYThetaStageParams& params) : stage_(params) {}

Status SimulatedStageDriver::drive(const std::array<double, 3>& volts) {
  for (double v : volts)
    if (!std::isfinite(v)) return Error{"bad_drive", "drive voltage is not finite"};
  volts_ = volts;
  return Ok{};
}

StageReadout SimulatedStageDriver::read() const {
  const Pose2 e = stage_.encoderPose();
  return StageReadout{{e.x, e.y, e.theta}, false};
}

void SimulatedStageDriver::advance(double /*dtS*/) { stage_.step({volts_[0], volts_[1], volts_[2]}); }

}  // namespace mtp
