// A calibration rig over a StageLink drive (calib/StageLinkRig) against the firmware's device code
// on a pseudo-terminal (tests/core/hw/StageLinkPeer.h): paced by the device's period, every
// drive() answers the newest frame even when the procedure did not read it, capture() stops a
// driven stage first (the procedure's thread cannot answer while it renders), and the camera sees
// the stage where the encoders put it.
#include <gtest/gtest.h>

#include "../hw/StageLinkPeer.h"
#include "mtp/calib/StageLinkRig.h"
#include "mtp/io/ProfileFile.h"

namespace mtp {
namespace {

using test::StageLinkPeer;

using test::connectDriver;

int enabledTicks(const std::vector<StageLinkPeer::Tick>& log, std::size_t from) {
  int n = 0;
  for (std::size_t i = from; i < log.size(); ++i) n += log[i].enabled;
  return n;
}

TEST(StageLinkRig, IsPacedByTheDeviceAndAnswersEveryFrameWithoutARead) {
  auto peer = StageLinkPeer::pty(2000, 1, 10);
  ASSERT_TRUE(peer);
  auto driver = connectDriver(*peer);
  ASSERT_TRUE(driver);
  StageLinkRig sl(driver, defaultProfile().setup);
  CalibrationRig& rig = sl.rig();
  EXPECT_EQ(rig.pacing(), RigPacing::RealTime);
  EXPECT_DOUBLE_EQ(rig.controlPeriodS(), 0.002);
  const std::int64_t t0 = rig.nowNs();
  const std::size_t before = peer->log().size();
  // A procedure that drives and ticks without reading (sysid's rest, friction's pause).
  for (int i = 0; i < 150; ++i) {
    ASSERT_TRUE(rig.drive({1.0, 0, 0}).ok());
    rig.tick();
  }
  // 150 periods of the device's clock (late wake-ups skip periods, never fewer).
  EXPECT_GE(rig.nowNs() - t0, 150 * 2'000'000LL);
  rig.stop();
  const auto log = peer->log();
  EXPECT_EQ(peer->device().watchdog_trips, 0u) << "a drive answered a stale frame";
  EXPECT_GT(enabledTicks(log, before), 120) << "of 150 driven periods";
  const StageReadout r = rig.read();
  EXPECT_FALSE(r.fault()) << r.faults;
  EXPECT_GT(r.encoder[0], 0.0) << "the peer's plant moved +X under +1 V";
}

TEST(StageLinkRig, CaptureStopsADrivenStageAndTheCameraSeesTheEncoders) {
  auto peer = StageLinkPeer::pty(2000, 1, 10);
  ASSERT_TRUE(peer);
  auto driver = connectDriver(*peer);
  ASSERT_TRUE(driver);
  StageLinkRig sl(driver, defaultProfile().setup);
  CalibrationRig& rig = sl.rig();
  ASSERT_TRUE(rig.showTarget(rig.centrePlacement()).ok());
  rig.tick();
  auto still = rig.capture();
  ASSERT_TRUE(still.ok()) << still.error().message;
  for (int i = 0; i < 60; ++i) {
    ASSERT_TRUE(rig.drive({2.0, 0, 0}).ok());
    rig.tick();
  }
  auto moved = rig.capture();
  ASSERT_TRUE(moved.ok()) << moved.error().message;
  const std::size_t afterCapture = peer->log().size();
  for (int i = 0; i < 20; ++i) rig.tick();
  const auto log = peer->log();
  ASSERT_GT(log.size(), afterCapture + 10);
  // The stop's e-stop flag zeroes the output on receipt: nothing after the capture is driven.
  EXPECT_EQ(enabledTicks(log, afterCapture + 1), 0);
  EXPECT_EQ(peer->device().watchdog_trips, 0u);
  // The stage moved (encoders), so the camera's view of the LCD did.
  EXPECT_GT(sl.driver().read().encoder[0], 10.0);
  ASSERT_EQ(still->gray.size, moved->gray.size);
  EXPECT_GT(cv::norm(still->gray, moved->gray, cv::NORM_L1), 0.0);
  // The next drive resumes (this host's own e-stop is cleared, not reported).
  ASSERT_TRUE(rig.drive({1.0, 0, 0}).ok());
  for (int i = 0; i < 10; ++i) {
    rig.tick();
    ASSERT_TRUE(rig.drive({1.0, 0, 0}).ok());
  }
  EXPECT_FALSE(rig.read().fault()) << rig.read().faults;
  EXPECT_GT(enabledTicks(peer->log(), afterCapture + 20), 0);
  rig.stop();
}

}  // namespace
}  // namespace mtp
