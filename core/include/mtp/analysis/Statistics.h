#pragma once
// Chapter-4 statistics of a measurement sample: mean, σ, 6σ resolution (Table 4.5), normal
// probability plot correlation (Fig 4.15), and the displacement regression (Tables 4.2-4.4).

#include <cstddef>
#include <span>
#include <vector>

#include "mtp/base/Result.h"

namespace mtp {

/// Mean, sample standard deviation (n − 1) and resolution r = 6σ of one coordinate.
struct SampleStatistics {
  std::size_t n = 0;
  double mean = 0;
  double stddev = 0;      ///< σ with the n − 1 denominator
  double resolution = 0;  ///< r = 6σ (the dissertation's definition, μ ± 3σ ≈ 99.73 %)
  double min = 0;
  double max = 0;
  bool operator==(const SampleStatistics&) const = default;
};

/// Statistics of `x`. Errors: AnalysisErrc::TooFewSamples (n < 2), AnalysisErrc::NotFinite.
Result<SampleStatistics> describeSample(std::span<const double> x);

/// Φ⁻¹(p), the standard normal quantile, p in (0, 1) (Acklam's rational approximation refined by
/// one Halley step: |error| < 1e-12).
double normalQuantile(double p);

/// Normal probability plot: the sorted sample against the normal z-values of the plotting
/// positions (i − 3/8)/(n + 1/4) (Blom), and their correlation coefficient (≈ 1 for normal data).
struct NormalProbabilityPlot {
  std::vector<double> sorted;
  std::vector<double> z;
  double correlation = 0;
};

/// Errors: AnalysisErrc::TooFewSamples (n < 3), AnalysisErrc::NotFinite, AnalysisErrc::ConstantSample (σ = 0).
Result<NormalProbabilityPlot> normalProbabilityPlot(std::span<const double> x);

/// Least-squares line measured = intercept + slope·known, correlation r, the slope of the line
/// through the origin, and the largest |measured − known| (the deviation from the true steps).
struct Regression {
  double slope = 0;
  double intercept = 0;
  double r = 0;
  double slopeThroughOrigin = 0;
  double maxDeviation = 0;
  bool operator==(const Regression&) const = default;
};

/// Errors: AnalysisErrc::TooFewSamples (n < 2 or sizes differ), AnalysisErrc::NotFinite, AnalysisErrc::ConstantSample
/// (no spread in known).
Result<Regression> linearRegression(std::span<const double> known, std::span<const double> measured);

}  // namespace mtp
