#include "mtp/widgets/FrameHistogram.h"

namespace mtp {

FrameHistogram FrameHistogram::of(const QImage& image) {
  FrameHistogram s;
  if (image.isNull()) return s;
  const QImage grey =
      image.format() == QImage::Format_Grayscale8 ? image : image.convertToFormat(QImage::Format_Grayscale8);
  for (int y = 0; y < grey.height(); ++y) {
    const uchar* row = grey.constScanLine(y);
    for (int x = 0; x < grey.width(); ++x) ++s.histogram[row[x]];
  }
  s.pixelCount = static_cast<long long>(grey.width()) * grey.height();
  if (s.pixelCount == 0) return s;
  const long long lowCut = s.pixelCount / 1000;  // 0.1 % quantile
  long long acc = 0;
  for (int level = 0; level < 256; ++level) {
    acc += s.histogram[level];
    if (acc > lowCut) {
      s.minLevel = level;
      break;
    }
  }
  acc = 0;
  for (int level = 255; level >= 0; --level) {
    acc += s.histogram[level];
    if (acc > lowCut) {
      s.maxLevel = level;
      break;
    }
  }
  long long saturated = 0;
  for (int level = kSaturatedLevelDn; level < 256; ++level) saturated += s.histogram[level];
  s.saturatedFraction = static_cast<double>(saturated) / static_cast<double>(s.pixelCount);
  const int sum = s.maxLevel + s.minLevel;
  s.contrastPercent = sum > 0 ? 100.0 * (s.maxLevel - s.minLevel) / sum : 0.0;
  return s;
}

std::string FrameHistogram::exposure() const {
  return pixelCount > 0 ? exposureVerdict(saturatedFraction, maxLevel) : std::string();
}

}  // namespace mtp
