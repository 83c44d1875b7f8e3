// The e-stop contract: latched at the path's fastest point, the stage (simulated from the
// continuous DC motor, eq. 5.5) stops on its own back-EMF within 100 ms and 100 µm, and stays put
// under zero drive; travel limits are enforced while the e-stop is latched.
#include <gtest/gtest.h>

#include <cmath>

#include "mtp/command/PathGenerators.h"
#include "mtp/runtime/Simulation.h"

namespace mtp {
namespace {

// Time of the plan's fastest segment, s.
double fastestTimeS(const PathPlan& p) {
  double best = 0, at = 0;
  for (std::size_t i = 1; i < p.points.size(); ++i) {
    const double dt = p.points[i].tS - p.points[i - 1].tS;
    if (dt <= 0) continue;
    const double v = std::hypot(p.points[i].xUm - p.points[i - 1].xUm, p.points[i].yUm - p.points[i - 1].yUm) / dt;
    if (v > best) {
      best = v;
      at = p.points[i - 1].tS;
    }
  }
  return at;
}

RunSummary eStopRun(const PathPlan& path, double atS, std::vector<TickSample>* ticks = nullptr) {
  RunConfig c;
  c.path = path;
  c.vision = VisionMode::Model;
  SimulationObservers obs;
  const auto k = static_cast<std::uint64_t>(std::llround(atS * c.controlHz));
  obs.eStopAt = [k](std::uint64_t i) { return i >= k; };
  if (ticks) obs.tick = [ticks](const TickSample& s) { ticks->push_back(s); };
  auto r = runSimulation(defaultSetup(), c, obs);
  EXPECT_TRUE(r.ok()) << r.error().message;
  return r.ok() ? *r : RunSummary{};
}

TEST(EStop, StopsWithinGoalsAtTheFastestPointOfHysteresisAndCircle) {
  for (const PathPlan& path : {hysteresisPath(), circlePath(1000, 1500)}) {
    const double at = fastestTimeS(path) + 0.2;  // the loop is up to speed there
    std::vector<TickSample> ticks;
    const RunSummary s = eStopRun(path, at, &ticks);
    ASSERT_TRUE(s.eStopped) << path.name;
    EXPECT_NEAR(s.eStopS, at, 0.002) << path.name;
    EXPECT_GT(s.eStopStopMs, 5.0) << path.name << ": the stage was moving";
    EXPECT_LE(s.eStopStopMs, 100.0) << path.name;
    EXPECT_LE(s.eStopTravelUm, 100.0) << path.name;
    EXPECT_GT(s.eStopTravelUm, 1.0) << path.name;
    ASSERT_FALSE(s.faults.empty());
    EXPECT_EQ(s.faults.front(), Fault::EStop);
    // 5 s under zero drive: the last second has no motion at all, and no drive.
    ASSERT_GT(ticks.size(), 5000u);
    const Pose2 a = ticks[ticks.size() - 1000].truth, b = ticks.back().truth;
    EXPECT_LT(std::hypot(b.x - a.x, b.y - a.y), 1e-3) << path.name;
    for (std::size_t i = ticks.size() - 1000; i < ticks.size(); ++i) EXPECT_EQ(ticks[i].voltage[0], 0.0);
  }
}

}  // namespace
}  // namespace mtp
