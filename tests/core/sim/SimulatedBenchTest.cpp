#include "mtp/sim/SimulatedBench.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <opencv2/core.hpp>

#include "mtp/control/StateSpace2.h"
#include "mtp/hw/HwErrc.h"
#include "mtp/sim/SimErrc.h"
#include "mtp/target/TargetRasterizer.h"

namespace mtp {
namespace {

SimulationTruth runTruth() { return SimulationTruth::forRuns(1, 0.001); }

// Drives all axes at `volts` for `ticks` periods through the bench's clock.
void driveFor(SimulatedBench& b, std::array<double, 3> volts, int ticks) {
  ASSERT_TRUE(b.stage().drive(volts).ok());
  const std::int64_t period = b.stage().periodNs();
  for (int i = 0; i < ticks; ++i) (void)b.clock().waitUntil(b.stage().timeNs() + period, period);
}

TEST(SimulatedStage, PlantIntegratesExactlyAtOne) {
  // The rounded ARX of eq. 5.10 has a pole at z = 1.0000865; the bench simulates the continuous
  // motor it maps to, whose position integrator sits exactly at z = 1.
  SimulatedBench b(defaultSetup(), runTruth());
  const StateSpace2& ss = b.stage().plant().axisX().discreteModel();
  EXPECT_EQ(ss.a(0, 0), 1.0);
  EXPECT_EQ(ss.a(1, 0), 0.0);
  EXPECT_GT(ss.a(1, 1), 0.0);
  EXPECT_LT(ss.a(1, 1), 1.0);  // the velocity decays on its own: e^{−αΔt}
}

TEST(SimulatedStage, InterpolatesThePoseBetweenControlPeriodsAndNotBeyondThePlant) {
  // A camera exposed between two control periods sees the stage between the two samples.
  SimulatedBench b(defaultSetup(), runTruth());
  b.startAt(5'000'000'000);
  driveFor(b, {3.0, -2.0, 0.0}, 200);
  const std::int64_t period = b.stage().periodNs();
  const std::int64_t tk = b.stage().timeNs() - 3 * period;
  const Pose2 a = b.stage().truePoseAt(tk), c = b.stage().truePoseAt(tk + period);
  ASSERT_GT(std::abs(c.x - a.x), 0.5);  // moving, µm per period
  const auto mid = b.stage().interpolatedTruePoseAt(tk + period / 4);
  ASSERT_TRUE(mid.has_value());
  EXPECT_NEAR(mid->x, a.x + 0.25 * (c.x - a.x), 1e-9);
  EXPECT_NEAR(mid->y, a.y + 0.25 * (c.y - a.y), 1e-9);
  // On a sample: that sample; the newest: the current pose; beyond it: not simulated yet.
  EXPECT_EQ(b.stage().interpolatedTruePoseAt(tk)->x, a.x);
  EXPECT_EQ(b.stage().interpolatedTruePoseAt(b.stage().timeNs())->x, b.stage().truePose().x);
  EXPECT_FALSE(b.stage().interpolatedTruePoseAt(b.stage().timeNs() + 1).has_value());
}

TEST(SimulatedStage, BrakesOnItsBackEmfWithZeroVolts) {
  SimulatedBench b(defaultSetup(), runTruth());
  driveFor(b, {3.0, -3.0, 0.0}, 300);  // ≈ 1.3 mm/s per axis
  const double v0 = std::hypot(b.stage().speed()[0], b.stage().speed()[1]);
  ASSERT_GT(v0, 1500.0);
  b.stage().stop();
  const Pose2 p0 = b.stage().truePose();
  int ticksToStill = -1;
  for (int i = 0; i < 60000; ++i) {  // one simulated minute under zero drive
    driveFor(b, {0, 0, 0}, 1);
    const auto v = b.stage().speed();
    if (ticksToStill < 0 && std::abs(v[0]) < 1.0 && std::abs(v[1]) < 1.0) ticksToStill = i + 1;
  }
  const Pose2 p1 = b.stage().truePose();
  // Mechanical time constant 1/α ≈ 11.4 ms: from 1.3 mm/s per axis to 1 µm/s in ln(1300)/α ≈ 82 ms, and
  // the coast is v0/α ≈ 48 µm; a minute later the stage has not moved on.
  EXPECT_GT(ticksToStill, 0);
  EXPECT_LE(ticksToStill, 95);
  const double coast = std::hypot(p1.x - p0.x, p1.y - p0.y);
  EXPECT_NEAR(coast, v0 / 88.0, 0.05 * v0 / 88.0);
  EXPECT_LT(std::abs(b.stage().speed()[0]), 1e-6);
}

TEST(SimulatedStage, LimitSwitchZeroesTheDriveAndIsReported) {
  SimulationTruth t = runTruth();
  t.limitXUm = 200;
  SimulatedBench b(defaultSetup(), t);
  driveFor(b, {2.0, 0, 0}, 400);
  EXPECT_TRUE(b.stage().read().has(StageFault::LimitX));
  // The drive is held at zero beyond the switch: the stage coasts to rest just past it.
  driveFor(b, {2.0, 0, 0}, 300);
  EXPECT_LT(b.stage().truePose().x, 200 + 30.0);  // 2 V ≈ 0.88 mm/s coasts ≈ 10 µm
  EXPECT_LT(std::abs(b.stage().speed()[0]), 1.0);
}

TEST(SimulatedStage, RefusesNonFiniteDrive) {
  SimulatedBench b(defaultSetup(), runTruth());
  EXPECT_EQ(b.stage().drive({std::numeric_limits<double>::quiet_NaN(), 0, 0}).error().code, HwErrc::BadDrive);
  EXPECT_EQ(b.stage().volts()[0], 0.0);
}

TEST(SimulatedCamera, RendersTheLcdWhereTheStageWasAtTheExposure) {
  SimulatedBench b(defaultSetup(), runTruth());
  EXPECT_EQ(b.camera().capture(0).error().code, SimErrc::CameraNoTarget);
  TargetState s;
  s.placement = b.centrePlacement();
  (void)b.lcd().show(s);
  auto f0 = b.camera().capture(0);
  ASSERT_TRUE(f0.ok()) << f0.error().message;
  double maxV = 0;
  cv::minMaxLoc(f0->gray, nullptr, &maxV);
  EXPECT_GT(maxV, 100);  // the cross-hairs is in view
  driveFor(b, {2.0, 0, 0}, 100);
  const std::int64_t tNow = b.stage().timeNs();
  // The camera pulls the pose at its exposure: an exposure at 0 still sees the stage at rest.
  EXPECT_EQ(b.camera().poseFor(b.stage().truePoseAt(0)), b.camera().poseFor(Pose2{}));
  // Eq. 6.1: the LCD point under the principal point moves with the stage displacement.
  const CameraPose moved = b.camera().poseFor(b.stage().truePoseAt(tNow));
  EXPECT_NEAR(moved.tXUm - b.camera().poseFor(Pose2{}).tXUm, b.stage().truePose().x, 1e-9);
  auto f1 = b.camera().capture(tNow);
  ASSERT_TRUE(f1.ok());
  EXPECT_GT(cv::norm(f0->gray, f1->gray, cv::NORM_L1), 0.0);
}

TEST(ModelSensor, GivesTheExactXBarOfEq61) {
  SimulatedBench b(defaultSetup(), runTruth());
  TargetState s;
  s.placement = b.centrePlacement();
  s.placement.stripeIndex += 3;  // one LCD pixel = 294/3·3 µm along X
  (void)b.lcd().show(s);
  driveFor(b, {1.0, 0.5, 0}, 50);
  const auto m = b.modelSensor().measure(b.stage().timeNs());
  ASSERT_TRUE(m.has_value());
  const Pose2 p = b.stage().truePose();
  EXPECT_NEAR(m->xBar.x, 3 * defaultSetup().lcd.pitchHUm / 3.0 - p.x, 1e-9);
  EXPECT_NEAR(m->xBar.y, -p.y, 1e-9);
}

}  // namespace
}  // namespace mtp
