#pragma once
// A straight line in the image, point + unit direction (px).

#include <Eigen/Core>

namespace mtp {

/// Line through `point` with unit `direction`, image px.
struct ImageLine {
  Eigen::Vector2d point = Eigen::Vector2d::Zero();
  Eigen::Vector2d direction = Eigen::Vector2d::UnitX();
  /// Signed distance of p from the line (positive towards the direction rotated +90°), px.
  double distance(const Eigen::Vector2d& p) const {
    return direction.x() * (p.y() - point.y()) - direction.y() * (p.x() - point.x());
  }
  bool operator==(const ImageLine&) const = default;
};

}  // namespace mtp
