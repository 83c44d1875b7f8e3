#pragma once
// Reads the embedded offset code (chapter 6, Fig 6.4/6.5; layout in target/OffsetCode.h) from a
// camera frame, using the estimated pose of the cross-hairs: every code element's centre is mapped
// LCD → image with eq. 4.7 around the estimated intersection (x, y, θ, M⁻¹), sampled (bilinear,
// averaged over the element's footprint), classified against a threshold halfway between the start
// marker's level and the darkest element, and the symbols / parity decoded. "The reading of the
// digital code must simply follow the estimated target orientation."
// Thread: const methods, safe to share.

#include <opencv2/core/mat.hpp>
#include <optional>

#include "mtp/base/Result.h"
#include "mtp/optics/CameraModel.h"
#include "mtp/target/LcdGeometry.h"
#include "mtp/target/OffsetCode.h"
#include "mtp/vision/PoseEstimate.h"

namespace mtp {

/// Samples and decodes the offset code of one frame.
class OffsetCodeReader {
 public:
  OffsetCodeReader(const CameraModel& camera, const LcdGeometry& lcd, const OffsetCodeLayout& layout);

  /// Decodes the code next to the intersection found by `estimate` in `gray8` (CV_8UC1).
  /// `stripePhase` = stripeIndex mod 3 of the vertical line when known; otherwise all three phases
  /// are tried and the one with the clearest start marker is used.
  /// Errors: VisionErrc::BadFormat, VisionErrc::CodeNotFound (start marker missing / outside the frame),
  /// TargetErrc::InvalidSymbol, TargetErrc::ParityErrorX, TargetErrc::ParityErrorY, TargetErrc::OffsetOutOfRange.
  Result<OffsetCodeWord> read(const cv::Mat& gray8, const PoseEstimate& estimate,
                              std::optional<int> stripePhase = std::nullopt) const;

 private:
  Result<OffsetCodeWord> readPhase(const cv::Mat& gray8, const PoseEstimate& estimate, int phase,
                                   double* startContrast) const;

  CameraModel camera_;
  LcdGeometry lcd_;
  OffsetCodeLayout layout_;
  std::vector<OffsetCodeCell> cells_;  // geometry of every element (lit flags ignored)
};

}  // namespace mtp
