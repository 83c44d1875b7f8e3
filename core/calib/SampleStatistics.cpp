#include "mtp/calib/SampleStatistics.h"

#include <cmath>

namespace mtp {

MeanSigma meanSigma(std::span<const double> values) {
  MeanSigma m;
  m.n = static_cast<int>(values.size());
  if (values.empty()) return m;
  double sum = 0;
  for (double v : values) sum += v;
  m.mean = sum / m.n;
  if (m.n < 2) return m;
  double ss = 0;
  for (double v : values) ss += (v - m.mean) * (v - m.mean);
  m.sigma = std::sqrt(ss / (m.n - 1));
  return m;
}

}  // namespace mtp
