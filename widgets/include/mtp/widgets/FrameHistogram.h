#pragma once
// Intensity statistics of one camera frame for the camera view: 256-bin histogram, extremes,
// saturation and the contrast of eq. 4.8. GUI thread; computed on the throttled display copy only,
// never on the vision thread's frame.

#include <QImage>
#include <array>
#include <string>

#include "mtp/calib/CameraTargetCheck.h"

namespace mtp {

/// Histogram, extremes, saturated fraction and contrast (eq. 4.8) of an 8-bit grey image.
struct FrameHistogram {
  std::array<int, 256> histogram{};
  int minLevel = 0;              ///< I_min, grey level 0-255
  int maxLevel = 0;              ///< I_max, grey level 0-255
  double saturatedFraction = 0;  ///< fraction of pixels ≥ kSaturatedLevelDn (the camera check's level)
  double contrastPercent = 0;    ///< eq. 4.8: (I_max − I_min)/(I_max + I_min)·100 %
  long long pixelCount = 0;

  /// True when more than `limit` of the pixels are saturated; the default is the camera & target
  /// check's limit (one threshold for the live view and the check).
  bool saturated(double limit = CameraTargetOptions{}.maxSaturatedFraction) const { return saturatedFraction > limit; }
  /// The camera & target check's verdict on this frame ("ok", "saturated: …", "dim: …"), with the
  /// 99.9 % level (maxLevel) as the target level.
  std::string exposure() const;

  /// Statistics of `image` (converted to Grayscale8 when it is not). An empty image gives zeros.
  /// I_min/I_max are taken as the 0.1 % and 99.9 % quantiles so one hot pixel does not decide eq. 4.8.
  static FrameHistogram of(const QImage& image);

  bool operator==(const FrameHistogram&) const = default;
};

}  // namespace mtp
