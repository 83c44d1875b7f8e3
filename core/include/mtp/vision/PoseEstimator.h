#pragma once
// Front door of core/vision: any frame (8/16-bit, mono/colour) → the configured method.
// Thread: one instance per thread.

#include <opencv2/core/mat.hpp>

#include "mtp/base/Result.h"
#include "mtp/vision/CheckerEstimator.h"
#include "mtp/vision/CrosshairEstimator.h"
#include "mtp/vision/GridEstimator.h"

namespace mtp {

/// Dispatches to CrosshairEstimator, CheckerEstimator or GridEstimator after toGray8 conversion.
class PoseEstimator {
 public:
  explicit PoseEstimator(const EstimatorConfig& config);
  /// Converts the frame with toGray8 (errors: VisionErrc::Unreadable, VisionErrc::UnsupportedFormat), then estimates.
  Result<PoseEstimate> estimate(const cv::Mat& image, EstimateOverlay* overlay = nullptr);
  const EstimatorConfig& config() const { return crosshair_.config(); }

 private:
  CrosshairEstimator crosshair_;
  CheckerEstimator checker_;
  GridEstimator grid_;
};

}  // namespace mtp
