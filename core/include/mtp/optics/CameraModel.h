#pragma once
// Camera model of eq. 4.7 with DESIGN.md's conventions:
//   (u, v) = (cx, cy) + R(θ)·M·(P_lcd − T)/s,  s = pixel_um · inv_magnification,
//   (cx, cy) = ((W−1)/2, (H−1)/2); M = diag(1, ±1) (mirror flips the image v axis).
// θ is the angle of the LCD +X axis in the image, from +u towards +v. T (µm, LCD frame) is the LCD
// point that lands on the principal point.

#include <Eigen/Core>

#include "mtp/geometry/Pose2.h"

namespace mtp {

/// Sensor and optics: pixel grid, pixel size, inverse magnification, mirror.
struct CameraModel {
  int width = 640;                   ///< px
  int height = 480;                  ///< px
  double pixelUm = 5.6;              ///< CCD pixel pitch, µm (square pixels)
  double invMagnification = 7.6641;  ///< M⁻¹ (LCD µm per sensor µm)
  bool mirror = false;               ///< image seen through a mirror (v flipped)

  /// LCD µm per image pixel: s = pixel_um · M⁻¹.
  double umPerPx() const { return pixelUm * invMagnification; }
  /// Principal point (cx, cy) = ((W−1)/2, (H−1)/2), px.
  Eigen::Vector2d principalPoint() const { return {(width - 1) / 2.0, (height - 1) / 2.0}; }
  bool operator==(const CameraModel&) const = default;
};

/// Extrinsics of one frame: rotation θ of the LCD +X axis in the image and the LCD point T (µm)
/// that lands on the principal point.
struct CameraPose {
  double theta = 0;  ///< rad
  double tXUm = 0;   ///< T, LCD µm
  double tYUm = 0;
  bool operator==(const CameraPose&) const = default;
};

/// LCD µm → image px (eq. 4.7).
Eigen::Vector2d lcdToImage(const CameraModel& cam, const CameraPose& pose, const Eigen::Vector2d& lcdUm);
/// Image px → LCD µm (inverse of eq. 4.7).
Eigen::Vector2d imageToLcd(const CameraModel& cam, const CameraPose& pose, const Eigen::Vector2d& px);
/// The pose that puts LCD point `lcdUm` at image point `px` with rotation θ.
CameraPose poseMapping(const CameraModel& cam, double theta, const Eigen::Vector2d& lcdUm, const Eigen::Vector2d& px);

}  // namespace mtp
