#include "mtp/optics/CameraModel.h"

#include <gtest/gtest.h>

using namespace mtp;

TEST(CameraModel, PrincipalPointIsImageCentre) {
  const CameraModel cam;
  EXPECT_DOUBLE_EQ(cam.principalPoint().x(), 319.5);
  EXPECT_DOUBLE_EQ(cam.principalPoint().y(), 239.5);
  EXPECT_NEAR(cam.umPerPx(), 42.91896, 1e-9);
}

TEST(CameraModel, LcdPlusXMovesAlongCosSin) {
  const CameraModel cam;
  const double theta = 0.4;
  const CameraPose pose{theta, 5000.0, 7000.0};
  const Eigen::Vector2d a = lcdToImage(cam, pose, {5000.0, 7000.0});
  const Eigen::Vector2d b = lcdToImage(cam, pose, {5000.0 + cam.umPerPx(), 7000.0});
  EXPECT_NEAR(a.x(), 319.5, 1e-12);
  EXPECT_NEAR(a.y(), 239.5, 1e-12);
  EXPECT_NEAR(b.x() - a.x(), std::cos(theta), 1e-12);
  EXPECT_NEAR(b.y() - a.y(), std::sin(theta), 1e-12);
}

TEST(CameraModel, ImageToLcdInvertsLcdToImage) {
  for (bool mirror : {false, true}) {
    CameraModel cam;
    cam.mirror = mirror;
    const CameraPose pose = poseMapping(cam, -1.1, {1234.0, 4321.0}, {100.25, 300.75});
    const Eigen::Vector2d px = lcdToImage(cam, pose, {1234.0, 4321.0});
    EXPECT_NEAR(px.x(), 100.25, 1e-9);
    EXPECT_NEAR(px.y(), 300.75, 1e-9);
    const Eigen::Vector2d back = imageToLcd(cam, pose, {17.0, 401.0});
    const Eigen::Vector2d again = lcdToImage(cam, pose, back);
    EXPECT_NEAR(again.x(), 17.0, 1e-9);
    EXPECT_NEAR(again.y(), 401.0, 1e-9);
  }
}
