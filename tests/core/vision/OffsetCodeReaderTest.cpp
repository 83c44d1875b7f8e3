#include "mtp/vision/OffsetCodeReader.h"

#include <gtest/gtest.h>

#include <cmath>

#include "mtp/optics/SyntheticCamera.h"
#include "mtp/target/TargetErrc.h"
#include "mtp/target/TargetRasterizer.h"
#include "mtp/vision/CrosshairEstimator.h"
#include "mtp/vision/VisionErrc.h"

namespace mtp {
namespace {

struct Rig {
  CameraModel camera;
  LcdGeometry lcd;
  TargetLayout layout;
  Rig() { layout.offsetCode.enabled = true; }
};

// Encode → rasterise → render a camera frame → estimate the pose → read the code back.
Result<OffsetCodeWord> roundTrip(const Rig& rig, double offX, double offY, double theta, std::uint64_t seed,
                                 int stripeIndex = 3 * 640 + 1) {
  TargetPlacement pl{stripeIndex, 512, offX, offY};
  auto lcdImage = rasterizeTarget(rig.lcd, rig.layout, pl);
  if (!lcdImage.ok()) return lcdImage.error();
  SyntheticCamera cam(rig.camera);
  const CameraPose pose = poseMapping(rig.camera, theta, {lcdImage->refXUm, lcdImage->refYUm},
                                      rig.camera.principalPoint() + Eigen::Vector2d(3.3, -2.1));
  auto frame = cam.render(*lcdImage, pose, seed);
  if (!frame.ok()) return frame.error();
  CrosshairEstimator est(EstimatorConfig{rig.camera, rig.lcd, rig.layout, {}});
  auto e = est.estimate(frame->gray);
  if (!e.ok()) return e.error();
  return OffsetCodeReader(rig.camera, rig.lcd, rig.layout.offsetCode).read(frame->gray, *e);
}

TEST(OffsetCodeReader, DecodesCodesFromRenderedFrames) {
  const Rig rig;
  const double xs[] = {0, 3, 48, 93};
  const double ys[] = {0, 6, 150, 291};
  int n = 0;
  for (double x : xs)
    for (double y : ys) {
      auto w = roundTrip(rig, x, y, 0.0, 1 + n);
      ASSERT_TRUE(w.ok()) << x << "," << y << ": " << w.error().message;
      EXPECT_NEAR(w->xUm, x, 1e-9);
      EXPECT_NEAR(w->yUm, y, 1e-9);
      ++n;
    }
}

TEST(OffsetCodeReader, FollowsTheEstimatedRotationAndAnyStripePhase) {
  const Rig rig;
  for (int phase = 0; phase < 3; ++phase)
    for (double theta : {-0.05, 0.03, 0.12}) {
      auto w = roundTrip(rig, 27, 201, theta, 7, 3 * 640 + phase);
      ASSERT_TRUE(w.ok()) << "phase " << phase << " θ " << theta << ": " << w.error().message;
      EXPECT_EQ(w->xCode, 9);
      EXPECT_EQ(w->yCode, 67);
    }
}

TEST(OffsetCodeReader, ReportsAMissingCode) {
  Rig rig;
  rig.layout.offsetCode.enabled = false;  // drawn without code
  TargetPlacement pl{3 * 640 + 1, 512, 0, 0};
  auto lcdImage = rasterizeTarget(rig.lcd, rig.layout, pl);
  ASSERT_TRUE(lcdImage.ok());
  SyntheticCamera cam(rig.camera);
  auto frame = cam.render(
      *lcdImage, poseMapping(rig.camera, 0.0, {lcdImage->refXUm, lcdImage->refYUm}, rig.camera.principalPoint()), 3);
  ASSERT_TRUE(frame.ok());
  CrosshairEstimator est(EstimatorConfig{rig.camera, rig.lcd, rig.layout, {}});
  auto e = est.estimate(frame->gray);
  ASSERT_TRUE(e.ok());
  OffsetCodeLayout codeLayout;
  codeLayout.enabled = true;
  auto w = OffsetCodeReader(rig.camera, rig.lcd, codeLayout).read(frame->gray, *e);
  ASSERT_FALSE(w.ok());
  EXPECT_EQ(w.error().code, VisionErrc::CodeNotFound);
  cv::Mat color(10, 10, CV_8UC3);
  EXPECT_EQ(OffsetCodeReader(rig.camera, rig.lcd, codeLayout).read(color, *e).error().code, VisionErrc::BadFormat);
}

TEST(OffsetCodeReader, ParityCatchesACorruptedBit) {
  const Rig rig;
  TargetPlacement pl{3 * 640 + 1, 512, 12, 30};
  auto lcdImage = rasterizeTarget(rig.lcd, rig.layout, pl);
  ASSERT_TRUE(lcdImage.ok());
  // Flip one X word bit on the LCD: its symbol (1,0,1) ↔ (0,1,0) stays valid, parity does not.
  auto word = encodeOffset(12, 30, rig.lcd, rig.layout.offsetCode);
  ASSERT_TRUE(word.ok());
  const int c0 = pl.stripeIndex / 3, r0 = pl.rowIndex;
  for (const OffsetCodeCell& c : offsetCodeCells(*word, rig.layout.offsetCode)) {
    if (c.axis != OffsetCodeAxis::X || c.role != OffsetCodeRole::Word || c.bit != 2) continue;
    cv::Vec3b& px = lcdImage->rgb.at<cv::Vec3b>(r0 + c.dy, c0 + c.dx);
    const uchar v = c.lit ? 0 : 255;
    px = cv::Vec3b(v, v, v);
  }
  SyntheticCamera cam(rig.camera);
  auto frame = cam.render(
      *lcdImage, poseMapping(rig.camera, 0.0, {lcdImage->refXUm, lcdImage->refYUm}, rig.camera.principalPoint()), 5);
  ASSERT_TRUE(frame.ok());
  CrosshairEstimator est(EstimatorConfig{rig.camera, rig.lcd, rig.layout, {}});
  auto e = est.estimate(frame->gray);
  ASSERT_TRUE(e.ok());
  auto w = OffsetCodeReader(rig.camera, rig.lcd, rig.layout.offsetCode).read(frame->gray, *e);
  ASSERT_FALSE(w.ok());
  EXPECT_EQ(w.error().code, TargetErrc::ParityErrorX);
}

}  // namespace
}  // namespace mtp
