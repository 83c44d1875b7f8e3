#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "mtp/command/CommandErrc.h"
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

// Runs `c` recording every tick; expects exactly one fault, vision loss, and returns the index of
// the first tick that carries it (-1 when none did).
std::ptrdiff_t firstVisionLossTick(const RunConfig& c, std::vector<TickSample>& ticks) {
  SimulationObservers obs;
  obs.tick = [&](const TickSample& t) { ticks.push_back(t); };
  auto r = runSimulation(defaultSetup(), c, obs);
  EXPECT_TRUE(r.ok());
  if (!r.ok()) return -1;
  EXPECT_EQ(r->faults.size(), 1u);
  EXPECT_TRUE(!r->faults.empty() && r->faults[0] == Fault::VisionLoss);
  const auto first = std::find_if(ticks.begin(), ticks.end(), [](const TickSample& t) { return t.faults != 0; });
  return first == ticks.end() ? -1 : first - ticks.begin();
}

TEST(ClosedLoop, IdealVisionFollowsHysteresisWithinThreeMicrons) {
  const RunSummary s = run(config(VisionMode::Ideal, 1000, 0));
  EXPECT_TRUE(s.completed);
  EXPECT_TRUE(s.faults.empty());
  EXPECT_LE(s.maxDevUm, 3.0);
  EXPECT_LT(s.predictorErrorRmsUm, 1e-6);  // ideal feedback: ŝ = x̄
}

TEST(ClosedLoop, WithoutATruthToCompareThePredictorErrorIsNotComputedNeverZero) {
  // Encoder feedback (as a hardware stage, where there is no truth): ē read 0 µm, a perfect
  // predictor, in every tick, the summary and the run file.
  RunConfig c = config(VisionMode::Model, 60, 0.0167, linePath(300, 200, 1500));
  c.feedback = FeedbackSource::Encoder;
  std::vector<TickSample> ticks;
  SimulationObservers obs;
  obs.tick = [&](const TickSample& t) { ticks.push_back(t); };
  auto r = runSimulation(defaultSetup(), c, obs);
  ASSERT_TRUE(r.ok()) << r.error().message;
  ASSERT_FALSE(ticks.empty());
  EXPECT_TRUE(std::all_of(ticks.begin(), ticks.end(), [](const TickSample& t) {
    return std::isnan(t.predictorErrorUm[0]) && std::isnan(t.predictorErrorUm[1]);
  }));
  EXPECT_TRUE(std::isnan(r->predictorErrorRmsUm));
  c.feedback = FeedbackSource::Vision;
  EXPECT_TRUE(std::isfinite(run(c).predictorErrorRmsUm));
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
  c.safety.visionLossUm = 0;  // the time rule alone
  std::vector<TickSample> ticks;
  // Stopped ≈ 0.3 s after the last good frame (+ latency), not at the end of the path.
  const std::ptrdiff_t k = firstVisionLossTick(c, ticks);
  EXPECT_LT(k, 1500);
  EXPECT_GT(k, 1250);
}

// The time rule lets a fast stage travel visionLossS · speed unseen; the distance rule stops it
// after vision_loss_um of encoder travel from where the last valid frame arrived.
TEST(Safety, VisionLossDistanceBoundsTheBlindTravel) {
  RunConfig c = config(VisionMode::Model, 60, 0.0167);
  c.visionFailAfterS = 1.0;
  c.safety.visionLossS = 10;  // the time rule out of the way
  c.safety.visionLossUm = 100;
  std::vector<TickSample> ticks;
  const std::ptrdiff_t k = firstVisionLossTick(c, ticks);
  ASSERT_GE(k, 0);
  const TickSample* first = &ticks[static_cast<std::size_t>(k)];
  EXPECT_GT(k, 1000);
  EXPECT_LT(k, 1300) << "stopped by distance long before the 10 s of the time rule";
  // Travel from the last frame exposed before the loss (t = 1.0 s, delivered 16.7 ms later) to
  // the fault: the limit (100 µm, raised to the path's 2.5 mm/s × 50 ms = 125 µm) plus one tick.
  const TickSample& atLoss = ticks[1017];
  const double blind = std::hypot(first->encoder[0] - atLoss.encoder[0], first->encoder[1] - atLoss.encoder[1]);
  EXPECT_LT(blind, 135.0);
  EXPECT_GT(blind, 60.0);
}

// After a fault the loop keeps ticking under zero drive until the stage is still, so the record
// shows how far it coasted; the fault is on every tick from the one it fired at.
TEST(Safety, TicksAreRecordedAfterAFaultUntilTheStageIsStill) {
  RunConfig c = config(VisionMode::Model, 60, 0.0167);
  c.safety.followingErrorUm = 0.2;
  std::vector<TickSample> ticks;
  SimulationObservers obs;
  obs.tick = [&](const TickSample& t) { ticks.push_back(t); };
  auto r = runSimulation(defaultSetup(), c, obs);
  ASSERT_TRUE(r.ok());
  ASSERT_FALSE(r->faults.empty());
  const auto first = std::find_if(ticks.begin(), ticks.end(), [](const TickSample& t) { return t.faults != 0; });
  ASSERT_NE(first, ticks.end());
  const std::size_t k = static_cast<std::size_t>(first - ticks.begin());
  ASSERT_GT(ticks.size(), k + 100) << "at least one 0.1 s stillness window after the fault";
  EXPECT_LE(ticks.size(), k + 1001) << "at most 1 s after the fault";
  for (std::size_t i = k; i < ticks.size(); ++i) {
    ASSERT_EQ(ticks[i].faults, first->faults) << i;
    if (i > k) {
      ASSERT_EQ(ticks[i].voltage, (std::array<double, 3>{0, 0, 0})) << i;
    }
  }
  const TickSample& a = ticks[ticks.size() - 101];
  const TickSample& b = ticks.back();
  EXPECT_LT(std::abs(b.encoder[0] - a.encoder[0]), 0.1 + 1e-9) << "still at the end (< 1 µm/s over 0.1 s)";
  EXPECT_LT(std::abs(b.encoder[1] - a.encoder[1]), 0.1 + 1e-9);
  EXPECT_NEAR(r->completionS, static_cast<double>(k + 1) * 1e-3, 1e-9) << "the run ended at the fault";
}

// With every check off and no valid frame the loop ran on its model alone: never complete.
TEST(Safety, ARunThatNeverHadAValidFrameIsNotComplete) {
  RunConfig c = config(VisionMode::Model, 60, 5.0, linePath(200, 0, 1000));  // no frame arrives in time
  c.safety.visionLossS = 0;
  c.safety.visionLossUm = 0;
  c.safety.followingErrorUm = 0;
  c.safety.visionEncoderUm = 0;
  const RunSummary s = run(c);
  EXPECT_FALSE(s.completed);
  EXPECT_EQ(s.finalState, RunState::Stopped);
  EXPECT_GE(s.ticks, 200u) << "it ran to the end of its path";
  // The same run with its frames is complete.
  c.latencyS = 0.0167;
  EXPECT_TRUE(run(c).completed);
}

TEST(Safety, TravelLimitsAreCheckedBeforeTheRun) {
  RunConfig c = config(VisionMode::Model, 60, 0.0167);
  c.safety.path.travelXUm = 2000;  // the hysteresis path spans 3 mm in X
  auto r = runSimulation(defaultSetup(), c);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, CommandErrc::PathLimits);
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

// The dense grid in the loop (issue 18 item 5): the LCD shows it, the camera renders it and the
// vision thread reads it with GridEstimator; the same line path as above, tighter.
TEST(ClosedLoopRender, GridTargetIsShownRenderedAndEstimated) {
  mtp::Setup setup = defaultSetup();
  setup.target.pattern = TargetPattern::Grid;
  const RunConfig c = config(VisionMode::Render, 60, 0.0167, linePath(300, 150, 1500));
  auto r = runSimulation(setup, c);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_TRUE(r->completed);
  EXPECT_TRUE(r->faults.empty());
  EXPECT_GT(r->frames, 10u);
  EXPECT_LE(r->maxDevUm, 3.0);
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
