#pragma once
// MTP Method 2 (chapter 4, "Checkered Pattern Identification"): edges of the 2×2 checker,
// the same perpendicular-constrained fit, the corner as the lines' intersection.
// Thread: one instance per thread.

#include <opencv2/core/mat.hpp>
#include <vector>

#include "mtp/base/Result.h"
#include "mtp/vision/EstimateOverlay.h"
#include "mtp/vision/EstimatorConfig.h"
#include "mtp/vision/PoseEstimate.h"

namespace mtp {

/// Checker corner + orientation (θ modulo π/2) from an 8-bit frame.
class CheckerEstimator {
 public:
  explicit CheckerEstimator(EstimatorConfig config);
  /// Same error codes as CrosshairEstimator::estimate.
  Result<PoseEstimate> estimate(const cv::Mat& gray8, EstimateOverlay* overlay = nullptr);
  const EstimatorConfig& config() const { return config_; }

 private:
  EstimatorConfig config_;
  cv::Mat gradU_, gradV_;
  std::vector<Eigen::Vector2d> points_;
};

}  // namespace mtp
