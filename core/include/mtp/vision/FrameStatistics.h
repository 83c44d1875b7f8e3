#pragma once
// Histogram statistics of an 8-bit frame: background, noise, target level, saturation.

#include <opencv2/core/mat.hpp>

namespace mtp {

/// Levels of an 8-bit frame, DN.
struct FrameStatistics {
  double background = 0;  ///< median (the background dominates a valid frame)
  double noise = 0;       ///< robust σ of the background (from the lower quartile)
  /// The same σ from quantiles interpolated within the histogram's integer levels (the integer
  /// quartile is off by up to 1 DN, a factor 2 at σ ≈ 2 DN): for noise models, not thresholds.
  double noiseFine = 0;
  double high = 0;               ///< level exceeded by the brightest 0.1 % of the pixels
  double saturatedFraction = 0;  ///< fraction of pixels ≥ 250
  bool operator==(const FrameStatistics&) const = default;
};

/// One histogram pass over `gray8` (CV_8UC1) restricted to `roi` (empty: whole frame).
FrameStatistics measureFrame(const cv::Mat& gray8, const cv::Rect& roi = cv::Rect());

}  // namespace mtp
