#pragma once
// Mean and sample standard deviation of a set of calibration samples.

#include <span>
#include <vector>

namespace mtp {

/// Mean ± σ (sample standard deviation, n − 1) of n samples; σ = 0 for n < 2.
struct MeanSigma {
  double mean = 0;
  double sigma = 0;
  int n = 0;
  bool operator==(const MeanSigma&) const = default;
};

/// Mean and σ of `values` (empty: all zero).
MeanSigma meanSigma(std::span<const double> values);

}  // namespace mtp
