#include "mtp/vision/PoseEstimator.h"

#include "mtp/vision/FrameInput.h"

namespace mtp {

PoseEstimator::PoseEstimator(const EstimatorConfig& config) : crosshair_(config), checker_(config), grid_(config) {}

Result<PoseEstimate> PoseEstimator::estimate(const cv::Mat& image, EstimateOverlay* overlay) {
  auto gray = toGray8(image);
  if (!gray.ok()) return gray.error();
  switch (crosshair_.config().options.method) {
    case EstimatorMethod::Checker:
      return checker_.estimate(*gray, overlay);
    case EstimatorMethod::Grid:
      return grid_.estimate(*gray, overlay);
    case EstimatorMethod::Crosshair:
      break;
  }
  return crosshair_.estimate(*gray, overlay);
}

}  // namespace mtp
