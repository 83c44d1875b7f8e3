#include "mtp/vision/PoseEstimator.h"

#include "mtp/vision/FrameInput.h"

namespace mtp {

PoseEstimator::PoseEstimator(const EstimatorConfig& config) : crosshair_(config), checker_(config) {}

Result<PoseEstimate> PoseEstimator::estimate(const cv::Mat& image, EstimateOverlay* overlay) {
  auto gray = toGray8(image);
  if (!gray.ok()) return gray.error();
  return crosshair_.config().options.method == EstimatorMethod::Checker ? checker_.estimate(*gray, overlay)
                                                                        : crosshair_.estimate(*gray, overlay);
}

}  // namespace mtp
