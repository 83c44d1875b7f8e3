#pragma once
// Result of one frame: target pose in the image (DESIGN.md conventions: pixel centres at integer
// (u, v); θ is the angle of the LCD +X axis from +u towards +v).

#include <Eigen/Core>

#include "mtp/vision/EstimateQuality.h"

namespace mtp {

/// Pose of the target in one frame, plus optics measured from the reference dots.
struct PoseEstimate {
  double xPx = 0;               ///< intersection (checker: corner), image u, px
  double yPx = 0;               ///< image v, px
  double thetaRad = 0;          ///< (−π, π] when thetaAbsolute, else (−π/4, π/4] (mod π/2)
  bool thetaAbsolute = false;   ///< θ fixed modulo 2π by the reference dots
  bool dotsMeasured = false;    ///< invMagnification / lcdPitchVUm come from the dots
  double invMagnification = 0;  ///< M⁻¹ (eq. 4.36), or the setup's value without dots
  double lcdPitchVUm = 0;       ///< V (eq. 4.36), or the setup's value without dots
  double xUm = 0;               ///< target relative to the principal point, LCD µm (LCD X)
  double yUm = 0;               ///< … LCD Y
  /// Covariance of (xPx, yPx, thetaRad), px² / px·rad / rad², of this frame's estimate: the final
  /// line fit's σ̂²-scaled inverse information propagated to the intersection and θ (see
  /// detail::jointFitCovariance). Zero when the method has no such fit.
  Eigen::Matrix3d covPx = Eigen::Matrix3d::Zero();
  /// σ of (xUm, yUm) in LCD µm from covPx through xUm/yUm's map (the θ lever arm included, the
  /// scale M⁻¹ held fixed), and σ of θ (rad).
  double sigmaXUm = 0;
  double sigmaYUm = 0;
  double sigmaThetaRad = 0;
  EstimateQuality quality;
  bool operator==(const PoseEstimate&) const = default;
};

}  // namespace mtp
