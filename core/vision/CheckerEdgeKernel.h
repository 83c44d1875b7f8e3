#pragma once
// Private to core/vision: the weights that turn a band of raw pixels across one checker edge into
// the position of the edge's equivalent step, free of the LCD's periodic texture and of the pixel
// phase (CheckerEstimator, improved Method 2).
//
// Math. Across an edge (coordinate t along the edge normal, px) the lit side is periodic with the
// LCD pitch P (stripes, black matrix). Smoothing the profile I(t) with g = box_P ∗ N(0, σκ²)
// removes every harmonic of P (box_P has zeros at k/P), so g∗I is flat on both sides and the
// centroid of its derivative over |t| ≤ h is the equivalent-step position. By parts,
//   t̂ = ∫ I·K dt / ∫ I·D dt,  K(t) = G(t) − h·[g(t−h) + g(t+h)],  D(t) = g(t+h) − g(t−h),
//   G(t) = ∫_{−h}^{h} g(y − t) dy,
// so the estimator is a fixed, smooth weight on the raw pixels (∫K = ∫D = 0: offset-free). The
// Gaussian factor keeps K, D smooth, so their sums over the pixel grid follow the integrals at any
// sub-pixel phase (with CheckerEstimator's tent bins along the line: noiseless frames, blur
// 0.7–2.5 px, any angle, 0.004 px RMS). K has lobes of height ≈ h/P at |t| ≈ h: noise and the
// LCD's non-periodic mura enter through them, so h is kept as small as the edge allows. The
// estimate is the equivalent step of the *light*, which the LCD's unequal stripe weights move off
// the stripe boundary: CheckerTexture measures that shift.

#include <vector>

namespace mtp::detail {

/// Tabulated K(t), D(t) for pitch P (px) and band half-width h (px); zero for |t| ≥ support().
class CheckerEdgeKernel {
 public:
  CheckerEdgeKernel(double periodPx, double halfWidthPx, double sigmaPx = 0.5);
  /// |t| beyond which K and D vanish, px.
  double support() const { return support_; }
  double halfWidth() const { return h_; }
  /// K(t) and D(t) by linear interpolation of the table; 0 outside the support.
  void eval(double t, double& k, double& d) const {
    const double x = (t + support_) * invStep_;
    if (!(x >= 0) || x >= last_) {
      k = d = 0;
      return;
    }
    const int i = static_cast<int>(x);
    const double f = x - i;
    k = k_[i] + f * (k_[i + 1] - k_[i]);
    d = d_[i] + f * (d_[i + 1] - d_[i]);
  }

 private:
  double h_, support_, invStep_, last_;
  std::vector<double> k_, d_;
};

}  // namespace mtp::detail
