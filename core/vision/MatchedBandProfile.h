#pragma once
// Method 1's matched (maximum-likelihood) per-bin line position (private header of core/vision).

#include <Eigen/Dense>
#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "EstimatorInternals.h"

namespace mtp::detail {

/// Matched position of one line in each bin of its band, the per-bin alternative to the band
/// centroid. Model: every pixel of the line sees the same symmetric cross profile μ(d − s) above
/// the background, with variance v(d) = σ_read² + κ·μ(d) (read + shot noise). μ is measured on
/// the frame itself: the mean intensity against d over the whole band (tent-splatted on a grid of
/// q = 1/8 px), symmetrised about d = 0 (the current line) so that it carries no position of its
/// own; it includes blur, pixel integration and clipping at 255 (saturated parts of μ get no
/// weight: a clipped pixel says nothing about s). One Gauss-Newton step of the weighted least
/// squares Σ (I − bg − μ(d − s))² / v from s = 0 gives per bin
///   s = −Σ (I − bg − μ)·u / Σ P,   u = μ'/v,  P = μ'²/v,   Var s = 1 / Σ P
/// (Σ P is the Fisher information Σ (∂μ_i/∂s)² / v_i of the bin's pixels: s reaches the
/// Cramér-Rao bound), which is the bin point d̄ = s with weight Σ P; ā is the P-weighted mean
/// along-line position of its runs. Iterated through the joint fit the fixed point is the ML line
/// (s → 0).
///
/// Two passes over the band: the first (every `profileStep`-th image line) tent-splats intensity
/// and count on the d grid for μ (integer fixed point); the second evaluates each pixel against
/// the tent-interpolated μ, u and P (one 32-byte table entry per node, fixed-point grid position,
/// single-precision per-run sums) and sums per bin, the bin being ⌊a/binLen⌋ of the run's centre.
/// A bin is cut by the image border (clipped), holds fewer than 60 % of the pixels of a full bin,
/// or carries less than a quarter of the median bin's information: left out.
class MatchedBandProfile {
 public:
  /// Bin points of line L (origin o, bands as forEachBandRun), bins of binLen px along the line
  /// (a < 0 and a > 0 never share a bin). readVar: σ_read² in DN²; shotDnPerDn: κ. Returns
  /// false when the band's pixels do not cover the d grid (a line within ~1e-3 rad of a pixel
  /// axis or of a low-order diagonal samples only a few sub-pixel phases): the caller keeps the
  /// centroid. profileStep > 1: μ from every profileStep-th image line (support scaled to match).
  bool binPoints(const cv::Mat& img, double background, double readVar, double shotDnPerDn, const Eigen::Vector2d& o,
                 const BandLine& L, double binLen, std::vector<BinPoint>& out, int profileStep = 1);

 private:
  struct Node {  // at grid node k: value and slope per node of μ, u, P (tent interpolation)
    float mu, dmu, u, du, p, dp, pad0, pad1;
  };
  struct BinSums {
    double num = 0, den = 0, pa = 0;
    int count = 0;
    bool clipped = false;
  };
  std::vector<std::int64_t> sI_, nI_;
  std::vector<double> s_, n_, mu_, u_, p_;
  std::vector<Node> nodes_;
  std::vector<BinSums> bins_;
};

}  // namespace mtp::detail
