// runtime/StageLinkBench against the firmware's device code on a pseudo-terminal
// (tests/core/hw/StageLinkPeer.h): which stage a run uses, what a run's bench refuses, the camera
// rendering from the device's encoders, and a run on the device's clock whose control thread is
// real-time from its very first tick (the start-up stall: a first tick at normal priority on a
// loaded machine tripped the device's watchdog).
#include <gtest/gtest.h>
#include <sched.h>

#include <opencv2/core.hpp>
#include <thread>

#include "../hw/StageLinkPeer.h"
#include "mtp/io/ProfileFile.h"
#include "mtp/runtime/RunSession.h"
#include "mtp/runtime/RuntimeErrc.h"
#include "mtp/runtime/StageLinkBench.h"

namespace mtp {
namespace {

using test::StageLinkPeer;

using test::connectDriver;

RunConfig deviceRun() {
  RunConfig c;
  c.pacing = Pacing::Device;
  c.vision = VisionMode::Render;
  c.controlHz = 1000;
  return c;
}

// The bench's clock, noting the scheduling policy of the thread that waits on it first.
class PolicyNotingClock final : public BenchClock {
 public:
  explicit PolicyNotingClock(BenchClock& inner) : inner_(inner) {}
  std::int64_t nowNs() const override { return inner_.nowNs(); }
  ClockWait waitUntil(std::int64_t tNs, std::int64_t periodNs) override {
    if (firstPolicy.load() < 0) firstPolicy = sched_getscheduler(0);
    return inner_.waitUntil(tNs, periodNs);
  }
  std::atomic<int> firstPolicy{-1};

 private:
  BenchClock& inner_;
};

TEST(StageLinkBench, TheOverrideWinsOverTheProfilesStage) {
  mtp::Setup s = defaultProfile().setup;
  EXPECT_EQ(StageLinkBench::stageSpec(s, ""), "");
  s.hardware.stage = "serial:/dev/ttyACM0";
  EXPECT_EQ(StageLinkBench::stageSpec(s, ""), "serial:/dev/ttyACM0");
  EXPECT_EQ(StageLinkBench::stageSpec(s, "udp:10.0.0.2:5005"), "udp:10.0.0.2:5005");
}

TEST(StageLinkBench, ARunsBenchRefusesAnotherPeriodAndGeometricErrors) {
  auto peer = StageLinkPeer::pty(2000, 1, 10);
  ASSERT_TRUE(peer);
  auto driver = connectDriver(*peer);
  ASSERT_TRUE(driver);
  const mtp::Setup s = defaultProfile().setup;
  auto wrongPeriod = StageLinkBench::forRun(driver, s, deviceRun());
  ASSERT_FALSE(wrongPeriod.ok());
  EXPECT_EQ(wrongPeriod.error().code, RuntimeErrc::StagePeriod);
  EXPECT_NE(wrongPeriod.error().message.find("2000 µs"), std::string::npos) << wrongPeriod.error().message;
  EXPECT_NE(wrongPeriod.error().message.find("1000 µs"), std::string::npos) << wrongPeriod.error().message;
  RunConfig geometric = deviceRun();
  geometric.controlHz = 500;
  geometric.geometricErrors = true;
  auto g = StageLinkBench::forRun(driver, s, geometric);
  ASSERT_FALSE(g.ok());
  EXPECT_EQ(g.error().code, RuntimeErrc::BadConfig);
  RunConfig ok = deviceRun();
  ok.controlHz = 500;
  auto b = StageLinkBench::forRun(driver, s, ok);
  ASSERT_TRUE(b.ok()) << b.error().message;
  const Bench bench = (*b)->bench();
  EXPECT_EQ(bench.stage, driver.get());
  EXPECT_EQ(bench.clock, &driver->clock());
  EXPECT_EQ(bench.target, &(*b)->simulation().lcd());
  EXPECT_NE(bench.camera, nullptr);
  EXPECT_EQ((*b)->sharedDriver().use_count(), driver.use_count());
}

TEST(StageLinkBench, TheCameraSeesTheStageWhereTheEncodersPutIt) {
  auto peer = StageLinkPeer::pty(2000, 1, 10);
  ASSERT_TRUE(peer);
  auto driver = connectDriver(*peer);
  ASSERT_TRUE(driver);
  RunConfig c = deviceRun();
  c.controlHz = 500;
  auto b = StageLinkBench::forRun(driver, defaultProfile().setup, c);
  ASSERT_TRUE(b.ok()) << b.error().message;
  Bench bench = (*b)->bench();
  TargetState shown;
  shown.placement = (*b)->simulation().centrePlacement();
  shown.shownNs = bench.clock->nowNs();
  shown.sequence = 1;
  (void)bench.target->show(shown);
  auto before = bench.camera->capture(bench.clock->nowNs());
  ASSERT_TRUE(before.ok()) << before.error().message;
  // Drive +X through the device until its encoders moved.
  for (int i = 0; i < 100 && driver->read().encoder[0] < 20; ++i) {
    (void)bench.clock->waitUntil(bench.clock->nowNs() + 2'000'000, 2'000'000);
    (void)driver->read();
    ASSERT_TRUE(driver->drive({3.0, 0, 0}).ok());
  }
  driver->stop();
  ASSERT_GE(driver->read().encoder[0], 20.0);
  auto after = bench.camera->capture(bench.clock->nowNs());
  ASSERT_TRUE(after.ok()) << after.error().message;
  EXPECT_GT(cv::norm(before->gray, after->gray, cv::NORM_L1), 0.0) << "the LCD moved in the image";
  // The frame at the earlier time still shows the stage where it was then.
  auto again = bench.camera->capture(before->exposureMidNs);
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(cv::norm(before->gray, again->gray, cv::NORM_L1), 0.0);
}

TEST(StageLinkBench, TheControlThreadIsRealTimeFromItsFirstTick) {
  auto peer = StageLinkPeer::pty(1000, 1, 20);
  ASSERT_TRUE(peer);
  auto driver = connectDriver(*peer);
  ASSERT_TRUE(driver);
  const mtp::Setup s = defaultProfile().setup;
  RunConfig c = deviceRun();
  c.path.name = "hold";
  c.path.points = {PathPoint{0, 0, 0, 0}, PathPoint{0.2, 0, 0, 0}};
  auto b = StageLinkBench::forRun(driver, s, c);
  ASSERT_TRUE(b.ok()) << b.error().message;
  Bench bench = (*b)->bench();
  PolicyNotingClock clock(*bench.clock);
  bench.clock = &clock;
  auto session = RunSession::create(s, c, bench);
  ASSERT_TRUE(session.ok()) << session.error().message;
  ASSERT_TRUE((*session)->start().ok());
  for (int i = 0; i < 500 && clock.firstPolicy.load() < 0; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_GE(clock.firstPolicy.load(), 0) << "the control thread never waited on the clock";
  (*session)->stop();
  (*session)->wait();
  if (!(*session)->realtimePriority()) GTEST_SKIP() << "no privilege for SCHED_FIFO: nothing to check";
  EXPECT_EQ(clock.firstPolicy.load(), SCHED_FIFO) << "the first tick waited at normal priority";
}

}  // namespace
}  // namespace mtp
