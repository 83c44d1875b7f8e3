#pragma once
// Private to core/vision: the standard normal's Φ and φ for the checker's blurred-aperture models
// (CheckerEdgeKernel, CheckerClippedEdge, the stripe-shift scale), which evaluate them 10⁴–10⁵
// times on a frame whose blur or pitch differs from the last one's.
//
// Math. Cubic Hermite interpolation between nodes x_i = −9 + i/32 of Φ (slope φ) and of φ
// (slope −xφ): |error| ≤ h⁴/384 · max|f⁗| with h = 1/32, i.e. < 2e-9 for Φ and < 4e-9 for φ;
// Φ = 0 or 1 and φ = 0 beyond ±9 (Φ(−9) = 1e-19). About 10× cheaper than std::erfc + std::exp.

#include <array>
#include <cmath>
#include <numbers>

namespace mtp::detail {

class StandardNormal {
 public:
  /// Φ(x) and φ(x) at once.
  static void eval(double x, double& cdf, double& pdf) {
    const double u = (x - kLo) * kInvStep;
    if (!(u > 0)) {  // x ≤ −9, or NaN (passed on)
      cdf = pdf = std::isnan(x) ? x : 0.0;
      return;
    }
    if (u >= kNodes - 1) {
      cdf = 1;
      pdf = 0;
      return;
    }
    const Table& T = table();
    const int i = static_cast<int>(u);
    const double t = u - i, t2 = t * t, t3 = t2 * t;
    const double h00 = 2 * t3 - 3 * t2 + 1, h10 = (t3 - 2 * t2 + t) * kStep, h01 = -2 * t3 + 3 * t2,
                 h11 = (t3 - t2) * kStep;
    const Node& a = T[i];
    const Node& b = T[i + 1];
    cdf = h00 * a.cdf + h10 * a.pdf + h01 * b.cdf + h11 * b.pdf;
    pdf = h00 * a.pdf + h10 * a.dpdf + h01 * b.pdf + h11 * b.dpdf;
  }
  static double cdf(double x) {
    double c, p;
    eval(x, c, p);
    return c;
  }
  static double pdf(double x) {
    double c, p;
    eval(x, c, p);
    return p;
  }

 private:
  static constexpr double kLo = -9, kStep = 1.0 / 32, kInvStep = 32;
  static constexpr int kNodes = 18 * 32 + 1;
  struct Node {
    double cdf, pdf, dpdf;
  };
  using Table = std::array<Node, kNodes>;
  static const Table& table() {
    static const Table t = [] {
      Table r{};
      for (int i = 0; i < kNodes; ++i) {
        const double x = kLo + i * kStep, p = std::exp(-0.5 * x * x) / std::sqrt(2 * std::numbers::pi);
        r[i] = {0.5 * std::erfc(-x / std::numbers::sqrt2), p, -x * p};
      }
      return r;
    }();
    return t;
  }
};

}  // namespace mtp::detail
