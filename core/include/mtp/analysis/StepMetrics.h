#pragma once
// Step-response metrics of a sampled response y_n = y(n·Δt), n = 0 …, to a step of size `reference`
// applied at t = 0 from y = 0.

#include <span>

namespace mtp {

/// Rise time 10-90 %, peak, overshoot, 2 % settling time. Times in s; NaN where not reached.
struct StepMetrics {
  double finalValue = 0.0;  ///< last sample
  double riseTimeS = 0.0;   ///< first 10 % → first 90 % of reference (linear interpolation)
  double peakValue = 0.0;
  double peakTimeS = 0.0;
  double overshootPercent = 0.0;  ///< 100·(peak − reference)/reference, ≥ 0
  double settlingTimeS = 0.0;     ///< last time |y − reference| > 2 % of |reference|, interpolated
  bool operator==(const StepMetrics&) const = default;
};

/// Metrics of `y` sampled at dtS for a step to `reference` (≠ 0).
StepMetrics computeStepMetrics(std::span<const double> y, double dtS, double reference);

}  // namespace mtp
