// runtime/JogAxes and the jog inside LoopCore: the ramped jog is stepped by the loop at its period,
// so the commanded velocity is smooth at 1 kHz (never above the jog speed), the stage follows
// without spikes, and the drive stays inside its range.
#include "mtp/runtime/JogAxes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "SimulatedLoop.h"
#include "mtp/runtime/RunConfigProfile.h"

namespace mtp {
namespace {

using testing_support::SimulatedLoop;

TEST(JogAxes, RampsEachAxisToItsGoalAndHoldsOnRequest) {
  JogAxes j;
  ASSERT_TRUE(j.setLimits(0, {.speed = 400, .accel = 2000}).ok());
  EXPECT_FALSE(j.setLimits(0, {.speed = -1, .accel = 2000}).ok());
  EXPECT_FALSE(j.setLimits(3, {.speed = 1, .accel = 1}).ok()) << "no fourth axis";
  EXPECT_EQ(j.limits(0).speed, 400) << "a refused limit changes nothing";
  j.moveBy(0, 100);
  j.moveBy(0, 100);  // the goal moves: 200 µm
  EXPECT_DOUBLE_EQ(j.goal(0), 200);
  double vmax = 0, prev = 0;
  int n = 0;
  while (!j.done() && n < 100000) {
    j.step(1e-3);
    vmax = std::max(vmax, (j.offset(0) - prev) / 1e-3);
    prev = j.offset(0);
    ++n;
  }
  EXPECT_TRUE(j.done());
  EXPECT_DOUBLE_EQ(j.offset(0), 200);
  EXPECT_LE(vmax, 400 * (1 + 1e-9));
  EXPECT_NEAR(n * 1e-3, JogProfile::moveDurationS(200, j.limits(0)), 0.01);

  j.moveTo(1, -50);
  for (int k = 0; k < 20; ++k) j.step(1e-3);
  EXPECT_FALSE(j.done());
  const double at = j.offset(1);
  j.hold();
  EXPECT_TRUE(j.done());
  EXPECT_EQ(j.offset(1), at) << "hold stands still where it is";
  EXPECT_EQ(j.velocity(1), 0.0);
}

TEST(JogAxes, TheLoopRampsAJogAtItsPeriodWithoutVelocitySpikesOrSaturation) {
  RunConfig c = applyProfile(defaultSetup());
  c.vision = VisionMode::Model;
  c.path.name = "hold";
  c.path.points = {PathPoint{0, 0, 0, 0}, PathPoint{1, 0, 0, 0}};
  auto loop = SimulatedLoop::create(defaultSetup(), c);
  ASSERT_TRUE(loop.ok()) << loop.error().message;
  std::vector<TickSample> ticks;
  loop->core->onTick([&](const TickSample& s) { ticks.push_back(s); });
  loop->core->pause();
  for (int k = 0; k < 200; ++k) loop->tick();  // settle on the start

  const double speed = 400;  // µm/s, reached in 0.2 s
  ASSERT_TRUE(loop->core->setJogLimits(0, {.speed = speed, .accel = speed / 0.2}).ok());
  loop->core->jog(0, 300.0);     // relative: 300 µm in X
  loop->core->jogTo(1, -120.0);  // absolute: Y to −120 µm
  const std::size_t from = ticks.size();
  RunProgress p = loop->core->progress();
  EXPECT_TRUE(p.jogging);
  EXPECT_EQ(p.jogCommands, 3u);
  int guard = 0;
  while (loop->core->progress().jogging && guard++ < 10000) loop->tick();
  for (int k = 0; k < 500; ++k) loop->tick();  // settle on the goal
  ASSERT_FALSE(loop->core->progress().jogging);
  ASSERT_GT(ticks.size(), from + 700);

  const double dt = 1e-3;
  double vCmd = 0, vTrue = 0, uMax = 0;
  for (std::size_t k = from + 1; k < ticks.size(); ++k) {
    vCmd = std::max(vCmd, std::abs(ticks[k].desired.x - ticks[k - 1].desired.x) / dt);
    uMax = std::max({uMax, std::abs(ticks[k].voltage[0]), std::abs(ticks[k].voltage[1])});
  }
  // The stage's velocity over 5 ms (the encoder's 1-count steps are not a velocity).
  for (std::size_t k = from + 5; k < ticks.size(); ++k)
    vTrue = std::max(vTrue, std::abs(ticks[k].truth.x - ticks[k - 5].truth.x) / (5 * dt));
  std::cout << "[ jog in the loop ] X 300 um at " << speed << " um/s: max commanded " << vCmd << " um/s, max true "
            << vTrue << " um/s, max |u| " << uMax << " V (saturation " << c.controller.saturationV << " V)\n";
  EXPECT_LE(vCmd, speed * (1 + 1e-9)) << "the command never moves faster than the jog speed";
  EXPECT_LE(vTrue, speed * 1.1) << "no velocity spike on the stage";
  EXPECT_LT(uMax, c.controller.saturationV) << "the drive stays inside its range";
  EXPECT_NEAR(ticks.back().desired.x, 300.0, 1e-9);
  EXPECT_NEAR(ticks.back().desired.y, -120.0, 1e-9);
  EXPECT_NEAR(ticks.back().truth.x, 300.0, 1.0);
  EXPECT_NEAR(ticks.back().truth.y, -120.0, 1.0);
}

TEST(JogAxes, ARunningLoopRefusesAJogAndAnEStopHoldsIt) {
  RunConfig c = applyProfile(defaultSetup());
  c.vision = VisionMode::Model;
  c.path.name = "hold";
  c.path.points = {PathPoint{0, 0, 0, 0}, PathPoint{5, 0, 0, 0}};
  auto loop = SimulatedLoop::create(defaultSetup(), c);
  ASSERT_TRUE(loop.ok());
  loop->tick();
  loop->core->jog(0, 100.0);  // running: refused, but counted (the sender knows it was taken)
  EXPECT_FALSE(loop->core->progress().jogging);
  EXPECT_EQ(loop->core->progress().jogCommands, 1u);
  loop->core->pause();
  loop->core->jog(0, 100.0);
  for (int k = 0; k < 50; ++k) loop->tick();
  ASSERT_TRUE(loop->core->progress().jogging);
  loop->core->eStop();
  loop->tick();
  const double at = loop->core->lastTick().desired.x;
  EXPECT_FALSE(loop->core->progress().jogging) << "the e-stop ends the jog where it is";
  for (int k = 0; k < 50; ++k) loop->tick();
  EXPECT_EQ(loop->core->lastTick().desired.x, at);
  EXPECT_LT(at, 100.0);
}

}  // namespace
}  // namespace mtp
