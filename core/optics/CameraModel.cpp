#include "mtp/optics/CameraModel.h"

namespace mtp {
namespace {
Eigen::Matrix2d mirrorMatrix(const CameraModel& cam) {
  Eigen::Matrix2d m = Eigen::Matrix2d::Identity();
  if (cam.mirror) m(1, 1) = -1.0;
  return m;
}
}  // namespace

Eigen::Vector2d lcdToImage(const CameraModel& cam, const CameraPose& pose, const Eigen::Vector2d& lcdUm) {
  const Eigen::Vector2d d = (lcdUm - Eigen::Vector2d(pose.tXUm, pose.tYUm)) / cam.umPerPx();
  return cam.principalPoint() + mirrorMatrix(cam) * (rotation(pose.theta) * d);
}

Eigen::Vector2d imageToLcd(const CameraModel& cam, const CameraPose& pose, const Eigen::Vector2d& px) {
  const Eigen::Vector2d d = rotation(-pose.theta) * (mirrorMatrix(cam) * (px - cam.principalPoint()));
  return Eigen::Vector2d(pose.tXUm, pose.tYUm) + d * cam.umPerPx();
}

CameraPose poseMapping(const CameraModel& cam, double theta, const Eigen::Vector2d& lcdUm, const Eigen::Vector2d& px) {
  const Eigen::Vector2d d = rotation(-theta) * (mirrorMatrix(cam) * (px - cam.principalPoint()));
  const Eigen::Vector2d t = lcdUm - d * cam.umPerPx();
  return {theta, t.x(), t.y()};
}

}  // namespace mtp
