#include <gtest/gtest.h>

#include <random>

#include "mtp/runtime/VisionRole.h"

namespace mtp {
namespace {

// The measured position is shift − x̄ (eq. 6.1): a frame showing `shown` at stage position p
// measures x̄ = shown − p.
Eigen::Vector2d measuredFor(const Eigen::Vector2d& shown, const Eigen::Vector2d& stageUm) { return shown - stageUm; }

TEST(PickShownShift, TakesTheTargetThatPutsTheStageWhereThePredictorSaysItWas) {
  std::mt19937 rng(1601);
  std::uniform_real_distribution<double> pos(-2000, 2000), err(-2, 2), stepSign(0, 1);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector2d before(pos(rng), pos(rng));
    // A hybrid target change: one LCD step (here 42.9 µm) on X or Y.
    const Eigen::Vector2d jump = stepSign(rng) < 0.5 ? Eigen::Vector2d(42.9, 0) : Eigen::Vector2d(0, -42.9);
    const Eigen::Vector2d after = before + jump;
    const Eigen::Vector2d stage(pos(rng), pos(rng));
    const Eigen::Vector2d predicted = stage + Eigen::Vector2d(err(rng), err(rng));  // a few µm off
    EXPECT_EQ(pickShownShift(measuredFor(before, stage), predicted, before, after), 0) << i;
    EXPECT_EQ(pickShownShift(measuredFor(after, stage), predicted, before, after), 1) << i;
  }
}

TEST(PickShownShift, RefusesABlendAFarPredictorAndEqualShifts) {
  const Eigen::Vector2d before(100, 50), after(142.9, 50), stage(10, 20);
  // A frame showing both targets measures about half-way.
  EXPECT_FALSE(pickShownShift(0.5 * (measuredFor(before, stage) + measuredFor(after, stage)), stage, before, after));
  // A predictor off by half a step cannot tell them apart.
  EXPECT_FALSE(pickShownShift(measuredFor(before, stage), stage + Eigen::Vector2d(21.45, 0), before, after));
  EXPECT_FALSE(pickShownShift(measuredFor(before, stage), stage, before, before));
}

}  // namespace
}  // namespace mtp
