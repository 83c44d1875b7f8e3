// Step-response metrics.
#include "mtp/analysis/StepMetrics.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mtp {
namespace {

// Time at which the sampled signal first reaches `level` (in the direction of the step).
double firstCrossing(std::span<const double> y, double dtS, double level, double sign) {
  for (std::size_t n = 1; n < y.size(); ++n) {
    if (sign * y[n] >= sign * level) {
      const double a = y[n - 1], b = y[n];
      const double f = b != a ? (level - a) / (b - a) : 0.0;
      return (static_cast<double>(n - 1) + f) * dtS;
    }
  }
  return std::numeric_limits<double>::quiet_NaN();
}

}  // namespace

StepMetrics computeStepMetrics(std::span<const double> y, double dtS, double reference) {
  StepMetrics m;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (y.empty() || reference == 0.0 || !(dtS > 0)) {
    m.riseTimeS = m.peakTimeS = m.settlingTimeS = nan;
    return m;
  }
  const double sign = reference > 0 ? 1.0 : -1.0;
  m.finalValue = y.back();
  m.riseTimeS = firstCrossing(y, dtS, 0.9 * reference, sign) - firstCrossing(y, dtS, 0.1 * reference, sign);
  std::size_t peak = 0;
  for (std::size_t n = 1; n < y.size(); ++n)
    if (sign * y[n] > sign * y[peak]) peak = n;
  m.peakValue = y[peak];
  m.peakTimeS = static_cast<double>(peak) * dtS;
  m.overshootPercent = std::max(0.0, 100.0 * (y[peak] - reference) / reference);
  const double band = 0.02 * std::abs(reference);
  m.settlingTimeS = 0.0;
  for (std::size_t n = y.size(); n-- > 1;) {
    if (std::abs(y[n] - reference) > band) {
      if (n + 1 >= y.size()) {
        m.settlingTimeS = nan;  // never settled within the record
      } else {
        // Interpolate the band exit between samples n and n+1.
        const double a = std::abs(y[n] - reference), b = std::abs(y[n + 1] - reference);
        const double f = a != b ? (a - band) / (a - b) : 0.0;
        m.settlingTimeS = (static_cast<double>(n) + f) * dtS;
      }
      break;
    }
  }
  return m;
}

}  // namespace mtp
