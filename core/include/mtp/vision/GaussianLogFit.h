#pragma once
// Appendix C: Gaussian f = A·exp(−(x−μ)²/2σ²) fitted by least squares of a parabola to ln f.

#include <span>

#include "mtp/base/Result.h"

namespace mtp {

/// Parameters of eq. C.1.
struct GaussianFit {
  double mean = 0;       ///< μ
  double sigma = 0;      ///< σ
  double amplitude = 0;  ///< A_G
  bool operator==(const GaussianFit&) const = default;
};

/// Eq. C.5-C.7 then C.4 over samples (x_i, y_i), y_i > 0 (others skipped); x is centred
/// internally for conditioning. Fails with VisionErrc::BadProfile when < 3 positive samples or c ≥ 0.
Result<GaussianFit> fitGaussianLog(std::span<const double> x, std::span<const double> y);

}  // namespace mtp
