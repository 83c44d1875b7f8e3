#include "mtp/vision/CheckerEstimator.h"

namespace mtp {

CheckerEstimator::CheckerEstimator(EstimatorConfig config) : config_(std::move(config)) {}

Result<PoseEstimate> CheckerEstimator::estimate(const cv::Mat&, EstimateOverlay*) {
  return Result<PoseEstimate>::fail("not_implemented", "checker estimator not implemented yet");
}

}  // namespace mtp
