#include "mtp/runtime/LoopCore.h"

#include <gtest/gtest.h>

#include <cmath>

#include "SimulatedLoop.h"
#include "mtp/command/CommandErrc.h"
#include "mtp/command/PathGenerators.h"
#include "mtp/runtime/Simulation.h"

namespace mtp {
namespace {

using testing_support::SimulatedLoop;

RunConfig modelConfig(PathPlan path) {
  RunConfig c;
  c.path = std::move(path);
  c.vision = VisionMode::Model;
  c.visionHz = 60;
  c.latencyS = 0.0167;
  return c;
}

TEST(LoopCore, ModelIsReinitialisedExactlyWhenTheTargetIsShown) {
  auto core = SimulatedLoop::create(defaultSetup(), modelConfig(linePath(600, 300, 1500)));
  ASSERT_TRUE(core.ok()) << core.error().message;
  std::vector<TickSample> ticks;
  core->core->onTick([&](const TickSample& s) { ticks.push_back(s); });
  while (!core->done()) core->tick();
  ASSERT_GT(ticks.size(), 100u);
  int changes = 0;
  for (std::size_t k = 1; k < ticks.size(); ++k) {
    const int ds = ticks[k].target.stripeIndex - ticks[k - 1].target.stripeIndex;
    const int dr = ticks[k].target.rowIndex - ticks[k - 1].target.rowIndex;
    const double jumpX = ticks[k].model.x - ticks[k - 1].model.x;
    const double jumpY = ticks[k].model.y - ticks[k - 1].model.y;
    if (ds != 0 || dr != 0) {
      ++changes;
      // x̂ (the model of x̄) jumps by the target displacement in the tick the target is shown
      // (eq. 6.11), up to the motion within one tick (< 2 µm at 1.5 mm/s).
      EXPECT_NEAR(jumpX, ds * 98.0, 2.5) << "tick " << k;
      EXPECT_NEAR(jumpY, dr * 294.0, 2.5) << "tick " << k;
    } else {
      EXPECT_LT(std::abs(jumpX), 2.5) << "tick " << k;
      EXPECT_LT(std::abs(jumpY), 2.5) << "tick " << k;
    }
  }
  EXPECT_GE(changes, 6);  // 600 µm in X = 6 stripes, 300 µm in Y = 1-2 rows
}

TEST(LoopCore, HybridReferenceIsTargetMinusCommandWithinTwoSteps) {
  auto core = SimulatedLoop::create(defaultSetup(), modelConfig(circlePath(400, 1500)));
  ASSERT_TRUE(core.ok());
  double maxRefX = 0, maxRefY = 0;
  core->core->onTick([&](const TickSample& s) {
    maxRefX = std::max(maxRefX, std::abs(s.reference.x));
    maxRefY = std::max(maxRefY, std::abs(s.reference.y));
  });
  while (!core->done()) core->tick();
  EXPECT_LE(maxRefX, 2 * 98.0 + 1e-9);
  EXPECT_LE(maxRefY, 2 * 294.0 + 1e-9);
  EXPECT_GT(maxRefX, 10.0);  // the reference really carries the fine command
}

TEST(LoopCore, RejectsBadConfigurationWithClearErrors) {
  RunConfig c = modelConfig(linePath(100, 0, 1000));
  c.visionHz = 0;
  auto r = SimulatedLoop::create(defaultSetup(), c);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("vision rate"), std::string::npos);
  c.visionHz = 1e-9;  // the run's time budget would scale with 1/f: it never finished
  r = SimulatedLoop::create(defaultSetup(), c);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("vision rate must be in [0.1"), std::string::npos) << r.error().message;
  c = modelConfig(linePath(100, 0, 1000));
  c.targetHz = 1e-9;
  r = SimulatedLoop::create(defaultSetup(), c);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("target rate"), std::string::npos) << r.error().message;
  c = modelConfig(linePath(30000, 0, 1000));
  r = SimulatedLoop::create(defaultSetup(), c);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, CommandErrc::PathLimits);
  c = modelConfig(PathPlan{});
  EXPECT_FALSE(SimulatedLoop::create(defaultSetup(), c).ok());
}

}  // namespace
}  // namespace mtp
