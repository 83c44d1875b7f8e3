#include "mtp/sim/ModelSensor.h"

#include "mtp/target/TargetRasterizer.h"

namespace mtp {

ModelSensor::ModelSensor(const LcdGeometry& lcd, TargetPattern pattern, const TargetPlacement& start,
                         const SimulatedStage& stage, const SimulatedLcd& display)
    : lcd_(lcd), pattern_(pattern), ref0_(targetReferenceUm(lcd, pattern, start)), stage_(stage), display_(display) {}

std::optional<ModelMeasurement> ModelSensor::measure(std::int64_t tNs) const {
  const std::optional<TargetState> shown = display_.stateAt(tNs);
  if (!shown) return std::nullopt;
  const Pose2 truth = stage_.truePoseAt(tNs);
  const Eigen::Vector2d target = targetReferenceUm(lcd_, pattern_, shown->placement) - ref0_;
  ModelMeasurement m;
  m.shown = *shown;
  // Eq. 6.1 with the code offset of eq. 6.3 subtracted: what the loop takes as x̄.
  m.xBar = {target.x() - shown->placement.codeOffsetXUm - truth.x,
            target.y() - shown->placement.codeOffsetYUm - truth.y, truth.theta};
  return m;
}

}  // namespace mtp
