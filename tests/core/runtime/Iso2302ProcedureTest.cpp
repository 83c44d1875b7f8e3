// runtime/Iso2302Procedure: the ISO 230-2 test as one run of the loop (shared by `mtp iso230` and
// the workbench's dialog): the plan is checked against the limits, the cycle's stops are counted as
// the command reaches them, and every measured stop lands in the standard's up/down sets.
#include <gtest/gtest.h>

#include <cmath>

#include "mtp/analysis/AnalysisErrc.h"
#include "mtp/runtime/Iso2302Procedure.h"
#include "mtp/runtime/RunConfigProfile.h"
#include "mtp/runtime/Simulation.h"

namespace mtp {
namespace {

Iso2302Plan shortPlan() {
  Iso2302Plan p;
  p.axis = 1;
  p.targetsUm = {300, 0};  // any order: sorted by the procedure
  p.repeats = 2;
  p.dwellS = 0.3;
  p.speedUmS = 1000;
  p.overrunUm = 50;
  return p;
}

RunConfig modelBase() {
  RunConfig c = applyProfile(defaultSetup());
  c.vision = VisionMode::Model;
  c.pacing = Pacing::VirtualClock;
  return c;
}

TEST(Iso2302Procedure, RefusesPlansOutsideTheLimitsNamingTheField) {
  const RunConfig base = modelBase();
  Iso2302Plan p = shortPlan();
  p.axis = 2;
  auto r = Iso2302Procedure::create(p, base);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, AnalysisErrc::Iso230Input);
  EXPECT_NE(r.error().message.find("axis"), std::string::npos);

  p = shortPlan();
  p.targetsUm = {0, base.safety.path.travelYUm};  // the overrun goes beyond the travel
  r = Iso2302Procedure::create(p, base);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("beyond the y travel"), std::string::npos) << r.error().message;

  p = shortPlan();
  p.speedUmS = 2 * base.safety.path.maxSpeedUmS;
  r = Iso2302Procedure::create(p, base);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("speed"), std::string::npos) << r.error().message;

  p = shortPlan();
  p.repeats = 1;
  EXPECT_FALSE(Iso2302Procedure::create(p, base).ok()) << "one approach per direction has no s_i";
  p = shortPlan();
  p.dwellS = 0;
  EXPECT_FALSE(Iso2302Procedure::create(p, base).ok());
}

TEST(Iso2302Procedure, RunsTheCycleCountsItsStopsAndMeasuresEveryApproach) {
  auto created = Iso2302Procedure::create(shortPlan(), modelBase());
  ASSERT_TRUE(created.ok()) << created.error().message;
  Iso2302Procedure proc = std::move(created).value();
  EXPECT_EQ(proc.config().protocol, CommandProtocol::Hybrid);
  EXPECT_EQ(proc.config().path.name, "iso230-y-2x2");
  ASSERT_EQ(proc.cycle().size(), 2u * (2 * 2 + 2));
  EXPECT_EQ(proc.progress().reached, 0u);

  std::size_t maxReached = 0, halfway = 0;
  SimulationObservers obs;
  obs.tick = [&](const TickSample& t) {
    proc.onTick(t);
    const Iso2302Progress p = proc.progress();
    EXPECT_GE(p.reached, maxReached) << "progress never goes back";
    maxReached = p.reached;
    if (p.reached == p.stops / 2 && halfway == 0) {
      halfway = p.reached;
      EXPECT_EQ(p.repeat, 1) << "the second cycle comes next";
      EXPECT_EQ(p.direction, 0) << "it starts with the overrun below the lowest target";
    }
    EXPECT_NEAR(t.desired.x, 0.0, 1e-9) << "the other axis stays at the start";
  };
  auto summary = runSimulation(defaultSetup(), proc.config(), obs);
  ASSERT_TRUE(summary.ok()) << summary.error().message;
  EXPECT_EQ(proc.progress().reached, proc.cycle().size());
  EXPECT_EQ(halfway, proc.cycle().size() / 2);

  const Iso2302Outcome out = proc.finish(*summary);
  ASSERT_TRUE(out.ok) << out.error;
  ASSERT_EQ(out.vision.targetsUm, (std::vector<double>{0, 300}));
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(out.vision.up[i].size(), 2u);
    EXPECT_EQ(out.vision.down[i].size(), 2u);
  }
  // Model vision measures the stage as it is (with its noise): vision and truth agree within the
  // expanded uncertainty of the two.
  const double u = std::hypot(out.visionResult.a.expandedUm, out.truthResult.a.expandedUm);
  EXPECT_NEAR(out.visionResult.a.value, out.truthResult.a.value, u);
  EXPECT_LT(out.truthResult.a.value, 2.0) << "vision feedback holds every stop within a few µm";
  EXPECT_EQ(out.record.at("axis"), "y");
  EXPECT_TRUE(out.record.contains("result_vision"));
  EXPECT_EQ(out.json.at("stops").get<std::size_t>(), proc.cycle().size());
}

TEST(Iso2302Procedure, AStoppedRunSaysWhichStopWasNotReached) {
  auto created = Iso2302Procedure::create(shortPlan(), modelBase());
  ASSERT_TRUE(created.ok());
  Iso2302Procedure proc = std::move(created).value();
  SimulationObservers obs;
  obs.tick = [&](const TickSample& t) { proc.onTick(t); };
  obs.stopAt = [&](std::uint64_t) { return proc.progress().reached >= 3; };
  auto summary = runSimulation(defaultSetup(), proc.config(), obs);
  ASSERT_TRUE(summary.ok());
  const Iso2302Outcome out = proc.finish(*summary);
  EXPECT_FALSE(out.ok);
  EXPECT_NE(out.error.find("was not reached"), std::string::npos) << out.error;
  EXPECT_FALSE(out.record.contains("result_vision"));
}

}  // namespace
}  // namespace mtp
