#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <opencv2/imgcodecs.hpp>

#include "mtp/hw/HwErrc.h"
#include "mtp/hw/MonotonicClock.h"
#include "mtp/hw/ReplayCamera.h"
#include "mtp/hw/VideoCaptureCamera.h"

namespace mtp {
namespace {

TEST(Cameras, MissingHardwareAndFilesGiveClearErrors) {
  auto v = VideoCaptureCamera::open("/nonexistent/video.avi");
  ASSERT_FALSE(v.ok());
  EXPECT_EQ(v.error().code, HwErrc::CameraOpen);
  EXPECT_NE(v.error().message.find("/nonexistent/video.avi"), std::string::npos);
  auto r = ReplayCamera::open("/nonexistent/frames");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, HwErrc::CameraOpen);
}

TEST(Cameras, ReplayReturnsRecordedFramesInOrderThenEnds) {
  const auto dir = std::filesystem::temp_directory_path() / "mtp-replay-test";
  std::filesystem::create_directories(dir);
  const char* names[] = {"f0.png", "f1.png", "f2.png"};
  for (int i = 0; i < 3; ++i) cv::imwrite((dir / names[i]).string(), cv::Mat(4, 4, CV_8UC1, cv::Scalar(10 * i)));
  auto cam = ReplayCamera::open(dir);
  ASSERT_TRUE(cam.ok()) << cam.error().message;
  for (int i = 0; i < 3; ++i) {
    auto f = (*cam)->capture(1000 * i);
    ASSERT_TRUE(f.ok());
    EXPECT_EQ(f->gray.at<uchar>(0, 0), 10 * i);
    EXPECT_EQ(f->exposureMidNs, 1000 * i);
  }
  EXPECT_EQ((*cam)->capture(0).error().code, HwErrc::CameraEnd);
}

TEST(MonotonicClock, SleepsToAnAbsoluteTimeAndCountsMissedPeriods) {
  MonotonicClock c;
  const std::int64_t t0 = c.nowNs();
  const ClockWait w = c.waitUntil(t0 + 2'000'000, 1'000'000);
  EXPECT_GE(w.nowNs, t0 + 2'000'000);  // never early
  EXPECT_FALSE(w.timedOut);
  // A time long past: returns at once and says how many whole periods were missed.
  const ClockWait late = c.waitUntil(w.nowNs - 5'500'000, 1'000'000);
  EXPECT_GE(late.missed, 5);
}

}  // namespace
}  // namespace mtp
