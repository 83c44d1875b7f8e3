#include "mtp/runtime/LatenessHistogram.h"

#include <algorithm>
#include <cmath>

namespace mtp {

int LatenessHistogram::binOf(double us) {
  if (!(us > 0)) return 0;
  if (us < kLinearBins) return static_cast<int>(us);
  const int i = static_cast<int>(std::floor(8.0 * std::log2(us / kLinearBins)));
  return kLinearBins + std::min(i, kLogBins);
}

double LatenessHistogram::upperEdgeUs(int bin) {
  if (bin < kLinearBins) return bin + 1.0;
  return kLinearBins * std::exp2((bin - kLinearBins + 1) / 8.0);
}

void LatenessHistogram::add(double latenessUs) {
  if (std::isnan(latenessUs)) return;
  const double us = std::max(latenessUs, 0.0);
  ++bins_[static_cast<std::size_t>(binOf(us))];
  ++count_;
  maxUs_ = std::max(maxUs_, us);
}

double LatenessHistogram::quantileUs(double p) const {
  if (count_ == 0) return 0.0;
  const double rank = std::clamp(p, 0.0, 1.0) * static_cast<double>(count_);
  std::uint64_t seen = 0;
  for (std::size_t b = 0; b < bins_.size(); ++b) {
    seen += bins_[b];
    if (seen > 0 && static_cast<double>(seen) >= rank) return std::min(upperEdgeUs(static_cast<int>(b)), maxUs_);
  }
  return maxUs_;
}

}  // namespace mtp
