#pragma once
// Method 1's matched (maximum-likelihood) per-bin line position (private header of core/vision).

#include <Eigen/Dense>
#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "EstimatorInternals.h"

namespace mtp::detail {

/// Matched position of one line in each bin of its band, the per-bin alternative to the band
/// centroid. Model: a pixel at distance d from the line and along-line LCD phase φ = a/P mod 1
/// (P: the LCD period along that line in image px) sees bg + (1 + α)·g(φ)·μ(d − s), with variance
/// v(d) = σ_read² + κ·μ(d) (read + shot noise) and α, s per bin. g is the line's brightness along
/// itself (the R/G/B stripe weights and fill along a lit row, the black matrix between rows along
/// a lit stripe, blurred), mean 1: per phase bin Σ(I − bg) / Σ μ(d) over the nodes well below 255
/// (a clipped core is flat whatever the phase). μ is measured on the frame itself: Σ(I − bg)·tent(d)
/// / Σ g(φ)·tent(d) over the whole band (tent-splatted on a grid of q = 1/8 px), symmetrised about
/// d = 0 (the current line) so that it carries no position of its own; it includes blur, pixel
/// integration and clipping at 255 (pixels the model puts near 255 get no weight: a clipped pixel
/// says nothing about s). Dividing by Σ g·tent instead of the count matters where the pixel grid
/// locks the brightness phase to the sub-pixel phase (a line whose pixel-phase cycle is a multiple
/// of P): there one side of the line is brighter in every bin and a single μ(d) reads that as a
/// shift (0.02 px, LineProfileFitTest). One Gauss-Newton step of the weighted least squares
/// Σ (I − bg − (1 + α)·g·μ(d − s))² / v from α = s = 0 gives per bin, with e = I − bg − g·μ,
/// u = μ'/v, P = μ'²/v and the sums A = Σ g²μ²/v, C = Σ g²μ·u, F = Σ g²·P,
///   s = (C·Σ e·g·μ/v − A·Σ e·g·u) / (A·F − C²),   Var s = 1 / (F − C²/A)
/// (F − C²/A is the Fisher information of the bin's pixels for s with α free: s reaches the
/// Cramér-Rao bound), the bin point d̄ = s with that weight; ā is the mean along-line position
/// of its runs weighted by F. C vanishes where a bin samples d evenly on both sides of the line;
/// where it does not (a bin sees only a few sub-pixel phases, as at slope 1:2) an amplitude the
/// model misses — g smeared by a magnification off the nominal, mura — would otherwise read as a
/// shift (±0.3 px bins, CrosshairEstimatorTest). Iterated through the joint fit the fixed point is
/// the ML line (s → 0).
///
/// Two passes over the band: the first (every k-th image line, k ≤ `profileStep` chosen not to
/// alias with the slope) tent-splats intensity and count on the d grid × phase bin (integer fixed
/// point); the second evaluates each pixel against the tent-interpolated μ, u, P, μ/v and g (one
/// 32-byte table entry per node, fixed-point grid position and phase, single-precision sums, four
/// pixels at a time with SSE2) and sums per bin, the bin being ⌊a/binLen⌋ of the run's centre. A
/// bin is cut by the image border (clipped), holds fewer than 60 % of the pixels of a full bin, or
/// carries less than a quarter of the median bin's information: left out.
/// A line's cross profile for MatchedBandProfile's parametric mode: a box of width w blurred by
/// a Gaussian of σ (optics blur and the pixel's own width together, σ² = σ_blur² + 1/12), px.
struct LineShape {
  double widthPx = 0, sigmaPx = 0;
};

class MatchedBandProfile {
 public:
  /// Bin points of line L (origin o, bands as forEachBandRun), bins of binLen px along the line
  /// (a < 0 and a > 0 never share a bin). readVar: σ_read² in DN²; shotDnPerDn: κ. Returns
  /// false when the band's pixels do not cover the d grid (a line within ~1e-3 rad of a pixel
  /// axis or of a low-order diagonal samples only a few sub-pixel phases): the caller keeps the
  /// centroid. profileStep > 1: μ from every k-th image line, k ≤ profileStep the largest step that
  /// does not alias with the line's slope against the pixel rows (support scaled to match).
  /// periodPx: P, the LCD period along the line in image px (≤ 1 or not finite: g ≡ 1). A P a
  /// fraction ε off drifts the phase by ε·(line length)/P periods: g smears towards 1 (the single
  /// profile), no worse.
  ///
  /// shape (parametric mode): μ(d) = A·[Φ((d + w/2)/σ) − Φ((d − w/2)/σ)] instead of the measured
  /// profile, A from the band's mean level (Σ_r μ(d₀ + r·Δd)·Δd = ∫μ = A·w for any sub-pixel
  /// phase of a smooth μ). It needs no sampling of the profile finely (no coverage refusal: a
  /// line on a pixel axis sees one sub-pixel phase), and as every function the fit sums over the
  /// pixels is smooth on the pixel scale (σ ≳ 0.6 px), the sums of its odd parts over any
  /// unit-spaced phase vanish: the fixed point is the line's centre at every sub-pixel phase even
  /// where w, σ or A are off (only the efficiency suffers). L.h should reach the profile's tails
  /// (w/2 + 4σ): the band's edge then cuts no weight.
  bool binPoints(const cv::Mat& img, double background, double readVar, double shotDnPerDn, const Eigen::Vector2d& o,
                 const BandLine& L, double binLen, std::vector<BinPoint>& out, int profileStep = 1, double periodPx = 0,
                 const LineShape* shape = nullptr);

 private:
  static constexpr int kPhaseBinsLog2 = 4, kPhaseBins = 1 << kPhaseBinsLog2;
  struct GainNode {  // g(φ) at a phase-bin centre and its step to the next
    float g = 1, dg = 0;
  };
  struct Node {                          // at grid node k: value and slope per node of μ, u, P (tent interpolation)
    float mu, dmu, u, du, p, dp, m, dm;  // m = μ/v
  };
  struct Sums5 {  // one run's share of a bin's normal equations (see binPoints)
    float ea = 0, es = 0, aa = 0, as = 0, ss = 0;
  };
  struct BinSums {
    double ea = 0, es = 0, aa = 0, as = 0, ss = 0, pa = 0;
    int count = 0;
    bool clipped = false;
  };
  std::vector<std::int64_t> sI_, nI_;
  std::vector<double> s_, n_, g_, mu_, dmu_, u_, p_, m_;
  double gain_[kPhaseBins] = {};
  GainNode gainT_[kPhaseBins];
  std::vector<Node> nodes_;
  std::vector<BinSums> bins_;
};

}  // namespace mtp::detail
