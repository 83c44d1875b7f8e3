#pragma once
// In-plane pose (x, y, θ) and angle helpers. Units: whatever the frame uses (µm on the LCD and the
// stage, px in the image); θ in rad, counter-clockwise from +x towards +y of the frame it lives in
// (in image coordinates, from +u towards +v, DESIGN.md "Conventions").

#include <Eigen/Core>
#include <cmath>
#include <numbers>

namespace mtp {

/// Wraps an angle to (−π, π].
inline double wrapPi(double a) {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  a = std::fmod(a, kTwoPi);
  if (a <= -std::numbers::pi) a += kTwoPi;
  if (a > std::numbers::pi) a -= kTwoPi;
  return a;
}

/// Wraps an angle to (−period/2, period/2] (θ modulo π/2 for a cross-hairs without reference dots).
inline double wrapPeriod(double a, double period) {
  a = std::fmod(a, period);
  if (a <= -period / 2) a += period;
  if (a > period / 2) a -= period;
  return a;
}

/// Rotation matrix R(θ) = [[cos, −sin], [sin, cos]].
inline Eigen::Matrix2d rotation(double theta) {
  const double c = std::cos(theta), s = std::sin(theta);
  Eigen::Matrix2d r;
  r << c, -s, s, c;
  return r;
}

/// A rigid in-plane transform / pose: p' = R(theta)·p + (x, y).
struct Pose2 {
  double x = 0;
  double y = 0;
  double theta = 0;

  Eigen::Vector2d translation() const { return {x, y}; }
  Eigen::Vector2d apply(const Eigen::Vector2d& p) const { return rotation(theta) * p + translation(); }
  Pose2 inverse() const {
    const Eigen::Vector2d t = -(rotation(-theta) * translation());
    return {t.x(), t.y(), -theta};
  }
  /// Composition (*this ∘ other): first other, then *this.
  Pose2 operator*(const Pose2& o) const {
    const Eigen::Vector2d t = apply(o.translation());
    return {t.x(), t.y(), wrapPi(theta + o.theta)};
  }
  bool operator==(const Pose2&) const = default;
};

}  // namespace mtp
