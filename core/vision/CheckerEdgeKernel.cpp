#include "CheckerEdgeKernel.h"

#include <algorithm>
#include <cmath>

#include "StandardNormal.h"

namespace mtp::detail {

CheckerEdgeKernel::CheckerEdgeKernel(double periodPx, double halfWidthPx, double sigmaPx) : h_(halfWidthPx) {
  const double P = std::max(periodPx, 1e-3), s = std::max(sigmaPx, 1e-3), h = halfWidthPx;
  support_ = h + 0.5 * P + 5 * s;
  constexpr double kStep = 1.0 / 32;
  invStep_ = 1 / kStep;
  const int n = static_cast<int>(std::ceil(2 * support_ * invStep_)) + 2;
  last_ = n - 1;
  // g(t) = (Φ((t + P/2)/σ) − Φ((t − P/2)/σ))/P; Γ(x) = ∫_{−∞}^{x} g = (Ψ(x + P/2) − Ψ(x − P/2))/P
  // with Ψ(x) = ∫_{−∞}^{x} Φ(y/σ) dy = x·Φ(x/σ) + σ·φ(x/σ).
  auto g = [&](double t) {
    return (StandardNormal::cdf((t + 0.5 * P) / s) - StandardNormal::cdf((t - 0.5 * P) / s)) / P;
  };
  auto psi = [&](double x) {
    double c, p;
    StandardNormal::eval(x / s, c, p);
    return x * c + s * p;
  };
  auto gamma = [&](double x) { return (psi(x + 0.5 * P) - psi(x - 0.5 * P)) / P; };
  k_.resize(n);
  d_.resize(n);
  for (int i = 0; i < n; ++i) {
    const double t = -support_ + i * kStep;
    const double gm = g(t - h), gp = g(t + h);
    k_[i] = gamma(h - t) - gamma(-h - t) - h * (gm + gp);
    d_[i] = gp - gm;
  }
}

}  // namespace mtp::detail
