#include "mtp/sim/SimulatedStage.h"
#include "mtp/hw/HwErrc.h"

#include <cmath>

namespace mtp {
namespace {

// One axis of the simulated stage: the identified ARX mapped to the continuous motor (eq. 5.9
// inverted), simulated by the exact ZOH discretisation of eq. 5.5.
AxisPlantParams physicalAxis(AxisPlantParams p, const ArxParams& arx, double dtS) {
  p.model = PlantModel{PlantModelKind::Continuous, arx, motorFromArx(arx)};
  p.dtS = dtS;
  return p;
}

XYThetaStageParams stageParams(const SimulationTruth& t) {
  XYThetaStageParams p;
  const double dt = t.controlPeriodS > 0 ? t.controlPeriodS : 0.001;
  p.x = physicalAxis(p.x, t.motorX, dt);
  p.y = physicalAxis(p.y, t.motorY, dt);
  p.theta = physicalAxis(p.theta, t.motorTheta, dt);
  for (AxisPlantParams* a : {&p.x, &p.y}) {
    a->friction.enabled = t.friction;
    a->friction.breakawayV = t.breakawayV;
    a->friction.coulombV = t.breakawayV * t.coulombFraction;
  }
  if (t.geometricErrors) p.errors = *t.geometricErrors;
  return p;
}

}  // namespace

SimulatedStage::SimulatedStage(const SimulationTruth& truth)
    : stage_(stageParams(truth)),
      limitXUm_(truth.limitXUm),
      limitYUm_(truth.limitYUm),
      periodNs_(std::llround((truth.controlPeriodS > 0 ? truth.controlPeriodS : 0.001) * 1e9)) {
  history_.push(timeNs_, stage_.truePose());
}

Status SimulatedStage::drive(const std::array<double, 3>& volts) {
  for (double v : volts)
    if (!std::isfinite(v)) {
      stop();
      return Status::fail(HwErrc::BadDrive, "drive voltage is not finite: the stage was stopped");
    }
  volts_ = volts;
  return Ok{};
}

StageReadout SimulatedStage::read() const {
  const Pose2 e = stage_.encoderPose();
  return StageReadout{{e.x, e.y, e.theta}, limitFaults_};
}

void SimulatedStage::startAt(std::int64_t t0Ns) {
  timeNs_ = t0Ns;
  std::lock_guard<std::mutex> lock(historyMutex_);
  history_.clear();
  history_.push(timeNs_, stage_.truePose());
  historyOriginNs_ = historyNewestNs_ = timeNs_;
}

void SimulatedStage::advance() {
  // Limit switches: beyond a switch the drive zeroes itself; the fault holds while the switch is
  // pressed (a real amplifier's limit input), so the stage can only coast to rest.
  const Pose2 n = stage_.nominalPose();
  limitFaults_ = 0;
  if (limitXUm_ > 0 && std::abs(n.x) > limitXUm_) limitFaults_ |= static_cast<std::uint32_t>(StageFault::LimitX);
  if (limitYUm_ > 0 && std::abs(n.y) > limitYUm_) limitFaults_ |= static_cast<std::uint32_t>(StageFault::LimitY);
  if (limitFaults_ != 0) volts_ = {0, 0, 0};
  stage_.step({volts_[0], volts_[1], volts_[2]});
  timeNs_ += periodNs_;
  std::lock_guard<std::mutex> lock(historyMutex_);
  history_.push(timeNs_, stage_.truePose());
  historyNewestNs_ = timeNs_;
}

Pose2 SimulatedStage::truePoseAt(std::int64_t tNs) const {
  std::lock_guard<std::mutex> lock(historyMutex_);
  if (auto p = history_.at(tNs)) return *p;
  return history_.latest().value_or(Pose2{});
}

std::optional<Pose2> SimulatedStage::interpolatedTruePoseAt(std::int64_t tNs) const {
  std::lock_guard<std::mutex> lock(historyMutex_);
  if (history_.empty() || tNs > historyNewestNs_) return std::nullopt;
  const std::optional<Pose2> a = history_.at(tNs);
  if (!a) return history_.latest().value_or(Pose2{});
  // Samples sit on the grid t_k = origin + k·T (advance() adds T each time): t_k ≤ tNs < t_k+1.
  const std::int64_t k = (tNs - historyOriginNs_) / periodNs_;
  const std::int64_t tk = historyOriginNs_ + k * periodNs_;
  if (tk + periodNs_ > historyNewestNs_ || tNs == tk) return *a;
  const std::optional<Pose2> b = history_.at(tk + periodNs_);
  if (!b) return *a;
  const double f = static_cast<double>(tNs - tk) / static_cast<double>(periodNs_);
  return Pose2{a->x + f * (b->x - a->x), a->y + f * (b->y - a->y), a->theta + f * (b->theta - a->theta)};
}

std::array<double, 3> SimulatedStage::speed() const {
  return {stage_.axisX().velocityRadS() * stage_.params().x.outputPerRad,
          stage_.axisY().velocityRadS() * stage_.params().y.outputPerRad,
          stage_.axisTheta().velocityRadS() * stage_.params().theta.outputPerRad};
}

}  // namespace mtp
