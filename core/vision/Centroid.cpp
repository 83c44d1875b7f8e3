#include "mtp/vision/Centroid.h"

#include <limits>

namespace mtp {

double intensityCentroid(const std::uint8_t* data, std::ptrdiff_t stride, int begin, int end, double background) {
  double sw = 0, swx = 0;
  for (int i = begin; i < end; ++i) {
    const double w = static_cast<double>(data[i * stride]) - background;
    sw += w;
    swx += w * i;
  }
  return sw > 0 ? swx / sw : std::numeric_limits<double>::quiet_NaN();
}

double thresholdedCentroid(const std::uint8_t* data, std::ptrdiff_t stride, int begin, int end, double threshold) {
  double sw = 0, swx = 0;
  for (int i = begin; i < end; ++i) {
    const double w = static_cast<double>(data[i * stride]);
    if (w <= threshold) continue;
    sw += w;
    swx += w * i;
  }
  return sw > 0 ? swx / sw : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace mtp
