#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <opencv2/imgcodecs.hpp>

#include "mtp/hw/ReplayCamera.h"
#include "mtp/hw/SimulatedCamera.h"
#include "mtp/hw/SimulatedStageDriver.h"
#include "mtp/hw/VideoCaptureCamera.h"
#include "mtp/target/TargetRasterizer.h"

namespace mtp {
namespace {

TEST(SimulatedStageDriver, DrivesThePlantAndStopsToZero) {
  SimulatedStageDriver d;
  ASSERT_TRUE(d.drive({2.0, -1.0, 0.0}).ok());
  for (int i = 0; i < 200; ++i) d.advance(0.001);
  EXPECT_GT(d.truePose().x, 50.0);
  EXPECT_LT(d.truePose().y, -25.0);
  EXPECT_NEAR(d.read().encoder[0], d.truePose().x, 0.5);  // 0.25 µm encoder counts
  d.stop();
  const double x = d.truePose().x;
  for (int i = 0; i < 500; ++i) d.advance(0.001);
  EXPECT_LT(d.truePose().x - x, 30.0);  // coasts to rest with zero drive (τ ≈ 12 ms at ≈ 0.9 mm/s)
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(d.drive({nan, 0, 0}).error().code, "bad_drive");
}

TEST(Cameras, MissingHardwareAndFilesGiveClearErrors) {
  auto v = VideoCaptureCamera::open("/nonexistent/video.avi");
  ASSERT_FALSE(v.ok());
  EXPECT_EQ(v.error().code, "camera_open");
  EXPECT_NE(v.error().message.find("/nonexistent/video.avi"), std::string::npos);
  auto r = ReplayCamera::open("/nonexistent/frames");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, "camera_open");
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
  EXPECT_EQ((*cam)->capture(0).error().code, "camera_end");
}

TEST(Cameras, SimulatedCameraNeedsASceneAndRendersIt) {
  SimulatedCamera cam(CameraModel{}, LcdGeometry{}, TargetLayout{}, RenderSettings{}, 1);
  EXPECT_EQ(cam.capture(0).error().code, "camera_no_scene");
  const TargetPlacement pl{3 * 640 + 1, 512, 0, 0};
  const Eigen::Vector2d ref = targetReferenceUm(LcdGeometry{}, TargetPattern::Crosshair, pl);
  ASSERT_TRUE(cam.setScene(pl, CameraPose{0, ref.x(), ref.y()}).ok());
  auto f = cam.capture(5);
  ASSERT_TRUE(f.ok());
  EXPECT_EQ(f->gray.cols, 640);
  EXPECT_EQ(f->gray.rows, 480);
  double maxV = 0;
  cv::minMaxLoc(f->gray, nullptr, &maxV);
  EXPECT_GT(maxV, 100);  // the cross-hairs is in view
  EXPECT_FALSE(cam.setScene(TargetPlacement{-5, 512, 0, 0}, CameraPose{}).ok());
}

}  // namespace
}  // namespace mtp
