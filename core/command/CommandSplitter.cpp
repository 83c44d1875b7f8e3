#include "mtp/command/CommandSplitter.h"

#include <cmath>

#include "mtp/geometry/Pose2.h"

namespace mtp {
namespace {

// Smallest multiple k of `step` with k·step ≥ v (tolerant to rounding noise of 1e-9 steps).
int ceilSteps(double v, double step) { return static_cast<int>(std::ceil(v / step - 1e-9)); }

}  // namespace

CommandSplitter::CommandSplitter(const LcdGeometry& lcd, double lcdAngleRad)
    : stepX_(lcd.stripePitchUm()), stepY_(lcd.pitchVUm), angle_(lcdAngleRad) {}

Eigen::Vector2d CommandSplitter::toLcd(const Eigen::Vector2d& stageUm) const {
  return rotation(angle_).transpose() * stageUm;
}

Eigen::Vector2d CommandSplitter::toStage(const Eigen::Vector2d& lcdUm) const { return rotation(angle_) * lcdUm; }

CommandSplit CommandSplitter::split(const Eigen::Vector2d& commandStageUm) const {
  CommandSplit s;
  s.commandLcdUm = toLcd(commandStageUm);
  s.stripeSteps = ceilSteps(s.commandLcdUm.x(), stepX_);
  s.rowSteps = ceilSteps(s.commandLcdUm.y(), stepY_);
  s.targetUm = {s.stripeSteps * stepX_, s.rowSteps * stepY_};
  s.fineUm = s.commandLcdUm - s.targetUm;
  // Rounding: keep −step < fine ≤ 0 exactly.
  if (s.fineUm.x() <= -stepX_) {
    --s.stripeSteps;
    s.targetUm.x() -= stepX_;
    s.fineUm.x() += stepX_;
  }
  if (s.fineUm.y() <= -stepY_) {
    --s.rowSteps;
    s.targetUm.y() -= stepY_;
    s.fineUm.y() += stepY_;
  }
  return s;
}

}  // namespace mtp
