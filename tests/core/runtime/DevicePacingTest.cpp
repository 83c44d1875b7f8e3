// Pacing::Device on a hardware bench: the loop runs on the drive's frames; missed periods are
// counted and never replayed, N in a row fault "overrun", a frame that never comes faults
// "stage_link". The "device" here is the simulated stage behind a scripted clock.
#include <gtest/gtest.h>

#include <chrono>
#include <map>
#include <thread>

#include "mtp/command/PathGenerators.h"
#include "mtp/runtime/RunBench.h"
#include "mtp/runtime/RunSession.h"

namespace mtp {
namespace {

// A drive's clock: real-time periods of the simulated stage, with scripted gaps (frames that do
// not come for some periods) and a scripted link loss.
class ScriptedDeviceClock final : public BenchClock {
 public:
  explicit ScriptedDeviceClock(SimulatedStage& stage) : inner_(stage, true) {}
  std::map<int, int> gaps;  // call index → periods missed
  int timeoutAt = -1;       // call index of the link loss (-1: never)

  std::int64_t nowNs() const override { return inner_.nowNs(); }
  ClockWait waitUntil(std::int64_t tNs, std::int64_t periodNs) override {
    const int k = calls_++;
    if (k == timeoutAt) return ClockWait{inner_.nowNs(), 0, true};
    const auto g = gaps.find(k);
    const int missed = g == gaps.end() ? 0 : g->second;
    ClockWait w = inner_.waitUntil(tNs + missed * periodNs, periodNs);
    w.missed = missed;
    return w;
  }

 private:
  SimulatedClock inner_;
  int calls_ = 0;
};

struct DeviceRun {
  RunSummary summary;
  std::vector<TickSample> ticks;
};

DeviceRun runOnDevice(RunConfig c, const std::map<int, int>& gaps, int timeoutAt) {
  const Setup setup = defaultSetup();
  auto sim = makeRunBench(setup, c, false);
  EXPECT_TRUE(sim.ok());
  ScriptedDeviceClock clock((*sim)->stage());
  clock.gaps = gaps;
  clock.timeoutAt = timeoutAt;
  Bench hw = (*sim)->bench();
  hw.clock = &clock;
  auto s = RunSession::create(setup, c, hw);
  EXPECT_TRUE(s.ok()) << (s.ok() ? "" : s.error().message);
  DeviceRun r;
  if (!s.ok()) return r;
  EXPECT_TRUE((*s)->start().ok());
  while ((*s)->running()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    (*s)->ticks().drain(r.ticks);
  }
  (*s)->wait();
  (*s)->ticks().drain(r.ticks);
  r.summary = (*s)->summary();
  return r;
}

RunConfig deviceConfig() {
  RunConfig c;
  c.path = linePath(300, 0, 1000);
  c.pacing = Pacing::Device;
  c.vision = VisionMode::Render;
  c.feedback = FeedbackSource::Encoder;  // the loop's timing, not the camera's, is under test
  return c;
}

TEST(DevicePacing, MissedFramesAreCountedNeverReplayed) {
  const DeviceRun r = runOnDevice(deviceConfig(), {{100, 2}, {200, 2}}, -1);
  EXPECT_TRUE(r.summary.completed) << (r.summary.faults.empty() ? "" : toString(r.summary.faults.front()));
  EXPECT_EQ(r.summary.missedTicks, 4u);
  ASSERT_EQ(r.ticks.size(), r.summary.ticks);
  int jumps = 0;
  for (std::size_t k = 1; k < r.ticks.size(); ++k) {
    const std::int64_t d = r.ticks[k].tNs - r.ticks[k - 1].tNs;
    ASSERT_GE(d, 1'000'000) << k;  // never two ticks for one period
    if (d == 3'000'000) ++jumps;   // the two missed periods were skipped, not run back to back
  }
  EXPECT_EQ(jumps, 2);
}

TEST(DevicePacing, TooManyMissedInARowFaultOverrun) {
  RunConfig c = deviceConfig();
  c.safety.maxMissedTicks = 3;
  const DeviceRun r = runOnDevice(c, {{100, 5}}, -1);
  EXPECT_FALSE(r.summary.completed);
  ASSERT_FALSE(r.summary.faults.empty());
  EXPECT_EQ(r.summary.faults.front(), Fault::Overrun);
}

TEST(DevicePacing, ALostLinkFaultsStageLinkAtOnce) {
  const DeviceRun r = runOnDevice(deviceConfig(), {}, 150);
  EXPECT_FALSE(r.summary.completed);
  ASSERT_FALSE(r.summary.faults.empty());
  EXPECT_EQ(r.summary.faults.front(), Fault::StageLink);
  // The fault fires on the tick that found no frame; from there the drive is zero (the loop goes on
  // recording while the stage coasts to rest).
  ASSERT_GT(r.ticks.size(), 150u);
  const std::uint32_t link = 1u << static_cast<int>(Fault::StageLink);
  EXPECT_EQ(r.ticks[149].faults & link, 0u);
  EXPECT_NE(r.ticks[150].faults & link, 0u);
  for (std::size_t k = 150; k < r.ticks.size(); ++k)
    ASSERT_EQ(r.ticks[k].voltage, (std::array<double, 3>{0, 0, 0})) << k;
}

TEST(DevicePacing, AHardwareBenchRefusesSimulatedVisionAndAVirtualClock) {
  const mtp::Setup setup = defaultSetup();
  RunConfig c = deviceConfig();
  auto sim = makeRunBench(setup, c, false);
  ASSERT_TRUE(sim.ok());
  c.vision = VisionMode::Model;
  auto s = RunSession::create(setup, c, (*sim)->bench());
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("simulated bench"), std::string::npos) << s.error().message;
  c = deviceConfig();
  c.pacing = Pacing::VirtualClock;
  EXPECT_FALSE(RunSession::create(setup, c, (*sim)->bench()).ok());
}

}  // namespace
}  // namespace mtp
