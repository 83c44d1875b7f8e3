#pragma once
// Robust first guess of the two perpendicular lines from transition points (replaces the
// dissertation's "first K points are on one line" assumption, which fails with distractors).

#include <Eigen/Core>
#include <span>
#include <vector>

#include "mtp/base/Result.h"
#include "mtp/vision/ImageLine.h"

namespace mtp {

/// Two perpendicular lines and the indices of the points near each.
struct CoarseLinePair {
  ImageLine a;  ///< the line with more support
  ImageLine b;  ///< perpendicular to a
  std::vector<int> inliersA;
  std::vector<int> inliersB;
  Eigen::Vector2d intersection() const;
};

/// Seeded RANSAC: line a from point pairs, then b ⟂ a through single points, each refined by
/// total least squares over its inliers (within `tolerancePx`). A line needs ≥ `minPoints`
/// inliers spanning ≥ `minExtentPx`. Errors: VisionErrc::NoTarget (no line), VisionErrc::OneLine (no second line).
Result<CoarseLinePair> findPerpendicularLines(std::span<const Eigen::Vector2d> points, double tolerancePx,
                                              int minPoints, double minExtentPx, unsigned seed = 20260101u);

}  // namespace mtp
