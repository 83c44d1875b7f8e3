#include "mtp/vision/FrameStatistics.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

namespace mtp {

FrameStatistics measureFrame(const cv::Mat& gray8, const cv::Rect& roiIn) {
  FrameStatistics s;
  const cv::Rect roi =
      roiIn.area() > 0 ? (roiIn & cv::Rect(0, 0, gray8.cols, gray8.rows)) : cv::Rect(0, 0, gray8.cols, gray8.rows);
  if (roi.area() <= 0) return s;
  // Sub-sample large frames: the statistics are robust and this keeps the pass cheap.
  const int step = roi.area() > 200000 ? 4 : (roi.area() > 50000 ? 2 : 1);
  // Four interleaved histograms: a mostly constant background would otherwise chain every
  // increment on the same counter through memory.
  std::array<std::array<std::uint32_t, 256>, 4> part{};
  std::array<std::uint32_t, 256> hist{};
  std::uint64_t total = 0;
  for (int v = roi.y; v < roi.y + roi.height; v += step) {
    const std::uint8_t* row = gray8.ptr<std::uint8_t>(v);
    int u = roi.x;
    const int end = roi.x + roi.width;
    for (; u + 3 * step < end; u += 4 * step) {
      ++part[0][row[u]];
      ++part[1][row[u + step]];
      ++part[2][row[u + 2 * step]];
      ++part[3][row[u + 3 * step]];
    }
    for (; u < end; u += step) ++part[0][row[u]];
  }
  for (int i = 0; i < 256; ++i) hist[i] = part[0][i] + part[1][i] + part[2][i] + part[3][i];
  for (auto h : hist) total += h;
  auto quantile = [&](double q) {
    const double target = q * static_cast<double>(total);
    double acc = 0;
    for (int i = 0; i < 256; ++i) {
      acc += hist[i];
      if (acc >= target) return static_cast<double>(i);
    }
    return 255.0;
  };
  // Level i stands for [i − ½, i + ½): the q-quantile interpolated within its level.
  auto fineQuantile = [&](double q) {
    const double target = q * static_cast<double>(total);
    double acc = 0;
    for (int i = 0; i < 256; ++i) {
      if (acc + hist[i] >= target && hist[i] > 0) return i - 0.5 + (target - acc) / hist[i];
      acc += hist[i];
    }
    return 255.0;
  };
  s.background = quantile(0.5);
  const double q25 = quantile(0.25);
  s.noise = std::max(0.5, (s.background - q25) / 0.6745);
  s.noiseFine = std::max(0.3, (fineQuantile(0.5) - fineQuantile(0.25)) / 0.6745);
  s.high = quantile(0.999);
  std::uint64_t sat = 0;
  for (int i = 250; i < 256; ++i) sat += hist[i];
  s.saturatedFraction = static_cast<double>(sat) / static_cast<double>(total);
  return s;
}

}  // namespace mtp
