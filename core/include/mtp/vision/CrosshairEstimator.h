#pragma once
// MTP Method 1 (chapter 4, "Cross-Hairs Target Identification through Newton-Raphson Method").
// Thread: one instance per thread (it keeps buffers and the previous frame's ROI).

#include <Eigen/Core>
#include <opencv2/core/mat.hpp>
#include <optional>
#include <vector>

#include "mtp/base/Result.h"
#include "mtp/vision/EstimateOverlay.h"
#include "mtp/vision/EstimatorConfig.h"
#include "mtp/vision/PoseEstimate.h"

namespace mtp {

/// Cross-hairs + reference dots → (x, y, θ) px, absolute θ, M⁻¹ and V.
class CrosshairEstimator {
 public:
  explicit CrosshairEstimator(EstimatorConfig config);

  /// Estimates the pose in an 8-bit monochrome frame (CV_8UC1). Errors (code): VisionErrc::BadFormat,
  /// VisionErrc::TooSmall, VisionErrc::TooLarge, VisionErrc::Saturated, VisionErrc::NoTarget, VisionErrc::OneLine,
  /// VisionErrc::LineTooWide, VisionErrc::IntersectionOutside, VisionErrc::FitFailed. `overlay` (optional) receives
  /// lines, points, dots.
  Result<PoseEstimate> estimate(const cv::Mat& gray8, EstimateOverlay* overlay = nullptr);

  /// Forgets the previous frame (ROI tracking and the tracked start begin from the full frame again).
  void reset() {
    previous_.reset();
    track_.reset();
  }
  const EstimatorConfig& config() const { return config_; }

 private:
  Result<PoseEstimate> estimateImproved(const cv::Mat& img, EstimateOverlay* overlay);
  Result<PoseEstimate> estimateDissertation(const cv::Mat& img, EstimateOverlay* overlay);

  EstimatorConfig config_;
  cv::Mat inverted_;
  cv::Mat transposed_;
  std::vector<Eigen::Vector2d> points_;
  std::optional<Eigen::Vector2d> previous_;
  /// Improved method with trackRoi: the last converged lines (intersection px, θ of line A, band
  /// half-widths px), the next frame's starting point.
  struct Track {
    Eigen::Vector2d x0;
    double theta = 0, hA = 0, hB = 0;
  };
  std::optional<Track> track_;
};

}  // namespace mtp
