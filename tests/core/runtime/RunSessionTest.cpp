#include "mtp/runtime/RunSession.h"

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <future>
#include <thread>

#include "StartSceneVideo.h"
#include "mtp/command/PathGenerators.h"
#include "mtp/hw/CameraSource.h"
#include "mtp/hw/HwErrc.h"
#include "mtp/runtime/RuntimeErrc.h"
#include "mtp/vision/CrosshairEstimator.h"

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

TEST(RunSession, RealTimeLoopNeverReplaysOrDoublesATick) {
  auto s = RunSession::create(defaultSetup(), shortRun(Pacing::RealTime));
  ASSERT_TRUE(s.ok()) << s.error().message;
  ASSERT_TRUE((*s)->start().ok());
  const std::vector<TickSample> ticks = drainAll(**s);
  const RunSummary sum = (*s)->summary();
  EXPECT_TRUE(sum.completed) << (sum.faults.empty() ? "" : toString(sum.faults.front()));
  // Every tick at most once, on the 1 ms schedule; a late wake-up skips the ticks it missed
  // (counted, never replayed back to back).
  ASSERT_EQ(ticks.size(), sum.ticks);  // executed ticks; the skipped ones are in missedTicks
  EXPECT_EQ((*s)->ticks().dropped(), 0u);
  for (std::size_t k = 1; k < ticks.size(); ++k) {
    const std::int64_t d = ticks[k].tNs - ticks[k - 1].tNs;
    ASSERT_GE(d, 1'000'000) << k;
    ASSERT_EQ(d % 1'000'000, 0) << k;
  }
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

// wait() on a run that must end: a hang fails the test (after the timeout the e-stop is reset so the
// thread can end and the test process does not hang).
bool waitReturns(RunSession& r, std::chrono::seconds timeout) {
  auto done = std::async(std::launch::async, [&r] { r.wait(); });
  if (done.wait_for(timeout) == std::future_status::ready) return true;
  r.resetEStop();
  done.wait();
  return false;
}

TEST(RunSession, StopEndsAnEStoppedRunAndWaitReturns) {
  RunConfig c = shortRun(Pacing::RealTime);
  c.path = linePath(2000, 0, 1000);
  auto s = RunSession::create(defaultSetup(), c);
  ASSERT_TRUE(s.ok());
  RunSession& r = **s;
  ASSERT_TRUE(r.start().ok());
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  r.eStop();
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_TRUE(r.running());
  r.stop();  // without a reset: the run is over, the drive stays at zero
  EXPECT_TRUE(waitReturns(r, std::chrono::seconds(5)));
  EXPECT_FALSE(r.running());
  const RunSummary sum = r.summary();
  ASSERT_FALSE(sum.faults.empty());
  EXPECT_EQ(sum.faults[0], Fault::EStop);
  // Commands after the end are harmless and do not restart anything.
  r.resetEStop();
  r.stop();
  r.wait();
  EXPECT_FALSE(r.running());
}

TEST(RunSession, ResetThenStopAfterEStopLetsWaitReturn) {
  RunConfig c = shortRun(Pacing::RealTime);
  c.path = linePath(2000, 0, 1000);
  auto s = RunSession::create(defaultSetup(), c);
  ASSERT_TRUE(s.ok());
  RunSession& r = **s;
  ASSERT_TRUE(r.start().ok());
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  r.eStop();
  r.resetEStop();
  r.stop();
  EXPECT_TRUE(waitReturns(r, std::chrono::seconds(5)));
  EXPECT_EQ(r.summary().finalState, RunState::Stopped);
}

TEST(RunSession, LatestFrameIsTheFrameTheVisionThreadEstimated) {
  RunConfig c = shortRun(Pacing::RealTime);
  c.vision = VisionMode::Render;
  c.path = linePath(1000, 0, 1000);
  auto s = RunSession::create(defaultSetup(), c);
  ASSERT_TRUE(s.ok()) << s.error().message;
  RunSession& r = **s;
  EXPECT_EQ(r.latestFrame(), nullptr);
  EXPECT_FALSE(r.hardwareCamera());
  r.setLiveFrameRateHz(20);
  ASSERT_TRUE(r.start().ok());
  std::shared_ptr<const LiveFrame> first, last;
  for (int i = 0; i < 100 && r.running(); ++i) {  // ≈ 0.5 s
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    if (auto f = r.latestFrame()) {
      if (!first) first = f;
      last = f;
    }
  }
  r.stop();
  r.wait();
  ASSERT_NE(first, nullptr);
  ASSERT_NE(last, nullptr);
  EXPECT_GT(last->sequence, first->sequence);  // published repeatedly
  EXPECT_EQ(last->source, "synthetic camera (simulated bench)");
  ASSERT_TRUE(last->estimated) << last->error;
  ASSERT_EQ(last->gray.cols, 640);
  EXPECT_FALSE(last->overlay.points1.empty());
  // The published image is the one the estimate came from: estimating it again gives the same pose,
  // and that pose is the measurement handed to the loop.
  const mtp::Setup setup = defaultSetup();
  CrosshairEstimator est(EstimatorConfig{setup.camera, setup.lcd, setup.target, {}});
  auto again = est.estimate(last->gray);
  ASSERT_TRUE(again.ok());
  EXPECT_DOUBLE_EQ(again->xPx, last->estimate.xPx);
  EXPECT_DOUBLE_EQ(again->yPx, last->estimate.yPx);
  EXPECT_TRUE(last->sample.valid);
  EXPECT_DOUBLE_EQ(last->sample.measured.x, last->estimate.xUm);
  // Throttled: 20 Hz publications of 60 frames/s (≈ every third frame; the first one at once).
  EXPECT_LE(2 * last->sequence, last->jobIndex + 2);
}

TEST(RunSession, HardwareCameraFromAVideoFileDrivesTheEstimator) {
  const mtp::Setup setup = defaultSetup();
  const auto video = testing_support::writeStartSceneVideo(setup, 40, "session");
  ASSERT_FALSE(video.empty()) << "no MJPEG writer";
  RunConfig c = shortRun(Pacing::RealTime);
  c.vision = VisionMode::Render;
  c.cameraSource = video.string();
  c.path = linePath(2000, 0, 1000);  // long enough for 10 frames (the file cannot follow it)
  auto s = RunSession::create(setup, c);
  ASSERT_TRUE(s.ok()) << s.error().message;
  RunSession& r = **s;
  EXPECT_TRUE(r.hardwareCamera());
  EXPECT_NE(r.cameraDescription().find(video.string()), std::string::npos);
  ASSERT_TRUE(r.start().ok());
  std::vector<FrameSample> frames;
  std::shared_ptr<const LiveFrame> live;
  for (int i = 0; i < 400 && r.running() && frames.size() < 10; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    r.frames().drain(frames);
    if (auto f = r.latestFrame()) live = f;
  }
  // The file cannot follow the simulated stage: the camera keeps saying "on target" while the
  // encoders see the stage run off, and the safety layer stops the run on that disagreement.
  for (int i = 0; i < 600 && r.running(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  r.stop();
  r.wait();
  std::filesystem::remove(video);
  const RunSummary sum = r.summary();
  ASSERT_FALSE(sum.faults.empty());
  EXPECT_EQ(sum.faults[0], Fault::VisionEncoderMismatch) << toString(sum.faults[0]);
  ASSERT_GE(frames.size(), 3u);
  // The file shows the start target under the principal point: x̄ ≈ 0 (MJPEG costs a little).
  int valid = 0;
  for (const FrameSample& f : frames) {
    if (!f.valid) continue;
    ++valid;
    EXPECT_NEAR(f.measured.x, 0.0, 3.0);
    EXPECT_NEAR(f.measured.y, 0.0, 3.0);
  }
  EXPECT_GE(valid, 3);
  ASSERT_NE(live, nullptr);
  EXPECT_NE(live->source.find("VideoCapture"), std::string::npos);
  EXPECT_EQ(live->truth, Pose2{});
}

TEST(RunSession, MissingOrMisusedHardwareCameraIsRefusedClearly) {
  RunConfig c = shortRun(Pacing::RealTime);
  c.vision = VisionMode::Render;
  c.cameraSource = "/no/such/camera.avi";
  auto s = RunSession::create(defaultSetup(), c);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().code, HwErrc::CameraSource);
  EXPECT_NE(s.error().message.find("/no/such/camera.avi"), std::string::npos);
  c.cameraSource = "0";
  c.vision = VisionMode::Model;
  auto m = RunSession::create(defaultSetup(), c);
  ASSERT_FALSE(m.ok());
  EXPECT_NE(m.error().message.find("render"), std::string::npos);
  c.vision = VisionMode::Render;
  c.pacing = Pacing::VirtualClock;
  auto v = RunSession::create(defaultSetup(), c);
  ASSERT_FALSE(v.ok());
  EXPECT_NE(v.error().message.find("real-time"), std::string::npos);
}

TEST(RunSession, ACameraOpenedLaterMustBeAttachedBeforeStart) {
  // CameraOpening::Later (the GUI opens the device off its thread): create() does not touch the
  // source (a missing file is not an error yet), start() refuses until a camera is attached.
  RunConfig c = shortRun(Pacing::RealTime);
  c.vision = VisionMode::Render;
  c.cameraSource = "/no/such/camera.avi";
  auto s = RunSession::create(defaultSetup(), c, CameraOpening::Later);
  ASSERT_TRUE(s.ok()) << s.error().message;
  EXPECT_TRUE((*s)->hardwareCamera());
  const Status started = (*s)->start();
  ASSERT_FALSE(started.ok());
  EXPECT_EQ(started.error().code, RuntimeErrc::CameraNone);
  EXPECT_NE(started.error().message.find("/no/such/camera.avi"), std::string::npos);
  EXPECT_EQ((*s)->attachCamera(nullptr).error().code, RuntimeErrc::CameraNone);
  EXPECT_FALSE((*s)->running());
  // A run without a hardware camera has nothing to attach.
  auto plain = RunSession::create(defaultSetup(), shortRun(Pacing::RealTime), CameraOpening::Later);
  ASSERT_TRUE(plain.ok());
  auto video = testing_support::writeStartSceneVideo(defaultSetup(), 2, "attach");
  ASSERT_FALSE(video.empty());
  auto cam = openCamera(video.string());
  ASSERT_TRUE(cam.ok()) << cam.error().message;
  EXPECT_EQ((*plain)->attachCamera(std::move(cam).value()).error().code, RuntimeErrc::BadConfig);
  std::filesystem::remove(video);
}

}  // namespace
}  // namespace mtp
