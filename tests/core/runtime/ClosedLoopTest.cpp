#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "mtp/command/PathGenerators.h"
#include "mtp/runtime/Simulation.h"

namespace mtp {
namespace {

RunConfig config(VisionMode v, double hz, double latencyS, PathPlan path = hysteresisPath()) {
  RunConfig c;
  c.path = std::move(path);
  c.vision = v;
  c.visionHz = hz;
  c.latencyS = latencyS;
  return c;
}

RunSummary run(const RunConfig& c) {
  auto r = runSimulation(defaultSetup(), c);
  EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().message);
  return r.ok() ? *r : RunSummary{};
}

TEST(ClosedLoop, IdealVisionFollowsHysteresisWithinThreeMicrons) {
  const RunSummary s = run(config(VisionMode::Ideal, 1000, 0));
  EXPECT_TRUE(s.completed);
  EXPECT_TRUE(s.faults.empty());
  EXPECT_LE(s.maxDevUm, 3.0);
  EXPECT_LT(s.predictorErrorRmsUm, 1e-6);  // ideal feedback: ŝ = x̄
}

TEST(ClosedLoop, SixtyHertzModelVisionStaysWithinFiveMicrons) {
  const RunSummary s = run(config(VisionMode::Model, 60, 0.0167));
  EXPECT_TRUE(s.completed);
  EXPECT_LE(s.maxDevUm, 5.0);
  EXPECT_NEAR(s.fVbHz, 60, 3);
}

TEST(ClosedLoop, SameSeedGivesIdenticalSummaryOtherSeedDiffers) {
  RunConfig c = config(VisionMode::Model, 60, 0.0167, linePath(500, 200, 1500));
  const RunSummary a = run(c), b = run(c);
  EXPECT_EQ(a, b);
  c.seed = 99;
  EXPECT_NE(run(c).rmsDevUm, a.rmsDevUm);
}

TEST(ClosedLoop, VisionLoopCorrectsGeometricErrorsThatAnEncoderLoopShows) {
  RunConfig c = config(VisionMode::Model, 60, 0.0167);
  c.geometricErrors = true;
  const RunSummary vision = run(c);
  c.feedback = FeedbackSource::Encoder;
  const RunSummary encoder = run(c);
  EXPECT_LE(vision.maxDevUm, 5.0);
  EXPECT_GT(encoder.maxDevUm, 2.0 * vision.maxDevUm);
}

TEST(ClosedLoop, SlowVisionCompletesAndPredictorBeatsNoPredictor) {
  RunConfig c = config(VisionMode::Model, 0.87, 1.15, linePath(600, 300, 1000));
  const RunSummary on = run(c);
  c.predictor = false;
  const RunSummary off = run(c);
  EXPECT_TRUE(on.completed);
  EXPECT_LT(on.maxDevUm, off.maxDevUm);
  EXPECT_LT(on.predictorErrorRmsUm, off.predictorErrorRmsUm);
}

TEST(ClosedLoop, DigitalCodeProtocolWithinTenMicrons) {
  RunConfig c = config(VisionMode::Model, 60, 0.0167, linePath(800, 400, 1000));
  c.protocol = CommandProtocol::DigitalCode;
  const RunSummary s = run(c);
  EXPECT_TRUE(s.completed);
  EXPECT_LE(s.maxDevUm, 10.0);
}

TEST(Safety, EStopDrivesToZeroAndLatches) {
  RunConfig c = config(VisionMode::Model, 60, 0.0167, linePath(1000, 0, 1000));
  std::vector<TickSample> ticks;
  SimulationObservers obs;
  obs.tick = [&](const TickSample& t) { ticks.push_back(t); };
  obs.eStopAt = [](std::uint64_t k) { return k == 300; };
  auto r = runSimulation(defaultSetup(), c, obs);
  ASSERT_TRUE(r.ok());
  ASSERT_EQ(r->faults.size(), 1u);
  EXPECT_EQ(r->faults[0], Fault::EStop);
  EXPECT_FALSE(r->completed);
  // The stage is simulated 5 s more under zero drive, so that its stop can be measured.
  ASSERT_EQ(ticks.size(), 300u + 5000u);
  for (std::size_t k = 300; k < ticks.size(); ++k) ASSERT_EQ(ticks[k].voltage, (std::array<double, 3>{0, 0, 0})) << k;
  EXPECT_TRUE(r->eStopped);
  EXPECT_LE(r->eStopStopMs, 100.0);
}

TEST(Safety, FollowingErrorLimitStopsTheRun) {
  RunConfig c = config(VisionMode::Model, 60, 0.0167);
  c.safety.followingErrorUm = 0.2;  // tighter than the measurement noise
  const RunSummary s = run(c);
  ASSERT_FALSE(s.faults.empty());
  EXPECT_EQ(s.faults[0], Fault::FollowingError);
  EXPECT_EQ(s.finalState, RunState::Faulted);
}

TEST(Safety, VisionLossWatchdogStopsTheRun) {
  RunConfig c = config(VisionMode::Model, 60, 0.0167);
  c.visionFailAfterS = 1.0;
  c.safety.visionLossS = 0.3;
  const RunSummary s = run(c);
  ASSERT_EQ(s.faults.size(), 1u);
  EXPECT_EQ(s.faults[0], Fault::VisionLoss);
  // Stopped ≈ 0.3 s after the last good frame (+ latency), not at the end of the path.
  EXPECT_LT(s.ticks, 1500u);
  EXPECT_GT(s.ticks, 1250u);
}

TEST(Safety, TravelLimitsAreCheckedBeforeTheRun) {
  RunConfig c = config(VisionMode::Model, 60, 0.0167);
  c.safety.path.travelXUm = 2000;  // the hysteresis path spans 3 mm in X
  auto r = runSimulation(defaultSetup(), c);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, "path_limits");
  EXPECT_NE(r.error().message.find("X travel"), std::string::npos);
}

}  // namespace
}  // namespace mtp

namespace mtp {
namespace {

TEST(ClosedLoopRender, RenderedFramesAndRealEstimatorKeepFiveMicrons) {
  RunConfig c = config(VisionMode::Render, 60, 0.0167, linePath(300, 150, 1500));
  const RunSummary s = run(c);
  EXPECT_TRUE(s.completed);
  EXPECT_GT(s.frames, 10u);
  EXPECT_LE(s.maxDevUm, 5.0);
}

TEST(ClosedLoopRender, DigitalCodeIsDecodedFromRenderedFrames) {
  RunConfig c = config(VisionMode::Render, 60, 0.0167, linePath(400, 300, 800));
  c.protocol = CommandProtocol::DigitalCode;
  const RunSummary s = run(c);
  EXPECT_TRUE(s.completed);
  EXPECT_EQ(s.codesDecoded, s.frames);
  EXPECT_GT(s.codesDecoded, 10u);
  EXPECT_EQ(s.parityErrors, 0u);
  EXPECT_LE(s.maxDevUm, 10.0);
}

}  // namespace
}  // namespace mtp
