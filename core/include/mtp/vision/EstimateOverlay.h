#pragma once
// What the estimator saw, for the GUI camera overlay and for debugging (filled on request).

#include <Eigen/Core>
#include <vector>

#include "mtp/vision/ImageLine.h"

namespace mtp {

/// Fitted lines, the transition / edge points used for each and the reference-dot centroids.
struct EstimateOverlay {
  ImageLine line1;                        ///< LCD-X line (lit row / horizontal edge)
  ImageLine line2;                        ///< LCD-Y line (lit stripe / vertical edge)
  std::vector<Eigen::Vector2d> points1;   ///< points fitted to line1, image px
  std::vector<Eigen::Vector2d> points2;   ///< points fitted to line2
  std::vector<Eigen::Vector2d> rejected;  ///< points dropped as outliers
  std::vector<Eigen::Vector2d> dots;      ///< reference-dot centroids in layout order
  Eigen::Vector2d intersection = Eigen::Vector2d::Zero();
  double exclusionRadiusPx = 0;  ///< neighbourhood of the intersection left out
  void clear() { *this = EstimateOverlay{}; }
};

}  // namespace mtp
