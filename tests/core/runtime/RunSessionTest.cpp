#include "mtp/runtime/RunSession.h"

#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "mtp/command/PathGenerators.h"

namespace mtp {
namespace {

RunConfig shortRun(Pacing pacing) {
  RunConfig c;
  c.path = linePath(150, 50, 1000);
  c.vision = VisionMode::Model;
  c.visionHz = 60;
  c.latencyS = 0.0167;
  c.pacing = pacing;
  return c;
}

// Drains the session until it ends; returns every tick sample.
std::vector<TickSample> drainAll(RunSession& s) {
  std::vector<TickSample> all;
  while (s.running()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    s.ticks().drain(all);
  }
  s.wait();
  s.ticks().drain(all);
  return all;
}

TEST(RunSession, RealTimeLoopLosesAndDoublesNoTick) {
  auto s = RunSession::create(defaultSetup(), shortRun(Pacing::RealTime));
  ASSERT_TRUE(s.ok()) << s.error().message;
  ASSERT_TRUE((*s)->start().ok());
  const std::vector<TickSample> ticks = drainAll(**s);
  const RunSummary sum = (*s)->summary();
  EXPECT_TRUE(sum.completed);
  ASSERT_EQ(ticks.size(), sum.ticks);
  EXPECT_EQ((*s)->ticks().dropped(), 0u);
  // Every tick exactly once, on the 1 ms schedule (late ticks are caught up, not skipped).
  for (std::size_t k = 1; k < ticks.size(); ++k) ASSERT_EQ(ticks[k].tNs - ticks[k - 1].tNs, 1'000'000) << k;
  // Vision ran on its own thread and delivered frames at ≈ f_V.B.
  EXPECT_GT(sum.frames, 5u);
  EXPECT_GE(sum.jitterMaxUs, sum.jitterMedianUs);
  EXPECT_LE(sum.maxDevUm, 10.0);
}

TEST(RunSession, EStopLatchesUntilResetAndCommandsAreNonBlocking) {
  RunConfig c = shortRun(Pacing::RealTime);
  c.path = linePath(2000, 0, 1000);
  auto s = RunSession::create(defaultSetup(), c);
  ASSERT_TRUE(s.ok());
  RunSession& r = **s;
  ASSERT_TRUE(r.start().ok());
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  r.eStop();
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_TRUE(r.running());  // latched: the loop holds the drive at zero until reset
  std::vector<TickSample> ticks;
  r.ticks().drain(ticks);
  ASSERT_FALSE(ticks.empty());
  EXPECT_EQ(ticks.back().voltage[0], 0.0);
  EXPECT_EQ(r.progress().state, RunState::Faulted);
  r.resetEStop();
  r.wait();
  const RunSummary sum = r.summary();
  ASSERT_FALSE(sum.faults.empty());
  EXPECT_EQ(sum.faults[0], Fault::EStop);
  EXPECT_FALSE(sum.completed);
  EXPECT_EQ(sum.finalState, RunState::Stopped);
}

TEST(RunSession, VirtualClockSessionCompletesAndBadConfigIsRejected) {
  auto s = RunSession::create(defaultSetup(), shortRun(Pacing::VirtualClock));
  ASSERT_TRUE(s.ok());
  ASSERT_TRUE((*s)->start().ok());
  (*s)->wait();
  EXPECT_TRUE((*s)->summary().completed);
  auto bad = RunSession::create(defaultSetup(), [] {
    RunConfig c = shortRun(Pacing::VirtualClock);
    c.latencyS = -1;
    return c;
  }());
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("latency"), std::string::npos);
}

}  // namespace
}  // namespace mtp
