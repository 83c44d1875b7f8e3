#include "mtp/command/CommandSplitter.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace mtp {
namespace {

TEST(CommandSplitter, TargetPlusFineEqualsCommandWithFineBelowOneStep) {
  const LcdGeometry lcd;  // 294 × 294 µm
  const CommandSplitter hm(lcd);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-5000, 5000);
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector2d cmd(u(rng), u(rng));
    const CommandSplit s = hm.split(cmd);
    EXPECT_NEAR((s.targetUm + s.fineUm - cmd).norm(), 0.0, 1e-9);
    EXPECT_LT(std::abs(s.fineUm.x()), lcd.pitchHUm / 3.0);
    EXPECT_LT(std::abs(s.fineUm.y()), lcd.pitchVUm);
    EXPECT_LE(s.fineUm.x(), 1e-9);  // target is the step at or beyond the command
    EXPECT_NEAR(s.targetUm.x(), s.stripeSteps * 98.0, 1e-9);
    EXPECT_NEAR(s.targetUm.y(), s.rowSteps * 294.0, 1e-9);
  }
}

TEST(CommandSplitter, ExactMultiplesNeedNoFineRemainder) {
  const CommandSplitter hm(LcdGeometry{});
  const CommandSplit s = hm.split({3 * 98.0, -2 * 294.0});
  EXPECT_EQ(s.stripeSteps, 3);
  EXPECT_EQ(s.rowSteps, -2);
  EXPECT_NEAR(s.fineUm.norm(), 0.0, 1e-9);
}

TEST(CommandSplitter, RotatesStageCommandsIntoLcdAxes) {
  const double a = 0.3;
  const CommandSplitter hm(LcdGeometry{}, a);
  const Eigen::Vector2d cmd(1000, 200);
  const CommandSplit s = hm.split(cmd);
  // x = R·x̃: the LCD-axes command rotated back gives the stage command.
  EXPECT_NEAR((hm.toStage(s.commandLcdUm) - cmd).norm(), 0.0, 1e-9);
  EXPECT_NEAR(s.commandLcdUm.x(), std::cos(a) * 1000 + std::sin(a) * 200, 1e-9);
  EXPECT_NEAR((s.targetUm + s.fineUm - s.commandLcdUm).norm(), 0.0, 1e-9);
}

}  // namespace
}  // namespace mtp
