#pragma once
// Private helpers shared by CrosshairEstimator and CheckerEstimator (not a public header).

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <opencv2/core.hpp>
#include <vector>

#include "mtp/geometry/Pose2.h"
#include "mtp/vision/PerpendicularLineFit.h"
#include "mtp/vision/PoseEstimate.h"

namespace mtp::detail {

inline constexpr double kPi = std::numbers::pi;

/// Per-bin sums along a line: Σw, Σw·a, Σw·d, Σw·d², pixel count, touched the image border.
struct Bin {
  double w = 0, wa = 0, wd = 0, wdd = 0;
  int count = 0;
  bool clipped = false;
};

/// Line n·(p − o) = c with unit direction t (n = t rotated +90°), band half-width h; the
/// along-line interval |t·(p − o)| < exclusion is left out (the other line, dots, the corner).
struct BandLine {
  Eigen::Vector2d t, n;
  double c = 0, h = 5, exclusion = 0;
};

/// One bin's centroid across the line (ā, d̄) and its weight.
struct BinPoint {
  double a, d, w;
};

inline bool insideImage(const Eigen::Vector2d& p, int cols, int rows) {
  return p.allFinite() && p.x() >= -0.5 && p.x() <= cols - 0.5 && p.y() >= -0.5 && p.y() <= rows - 0.5;
}

/// ⌊x⌋ and ⌈x⌉ for |x| < 2³¹ without a libm call (x86-64's baseline has no roundsd): the band
/// walk needs four per image line.
inline int floorToInt(double x) {
  const int i = static_cast<int>(x);
  return i - (x < i ? 1 : 0);
}
inline int ceilToInt(double x) {
  const int i = static_cast<int>(x);
  return i + (x > i ? 1 : 0);
}

/// Visits the band |d| ≤ h of line L (origin o) run by run: fn(px, stride, n, d0, dd, a, clipped, k) for
/// the n pixels px[r·stride] (r < n) of one image line with d = d0 + r·dd, at along-line position a
/// (run centre; runs are ≈ 2h px long across the line); runs are cut at the exclusion |a| < L.exclusion.
/// clipped = the run's image line meets the image border inside the band; k = the outer image line
/// (row for a steep line, column for a flat one). `outerStep` > 1 visits every outerStep-th outer line.
template <typename Fn>
void forEachBandRun(const cv::Mat& img, const Eigen::Vector2d& o, const BandLine& L, Fn&& fn, int outerStep = 1) {
  const int cols = img.cols, rows = img.rows;
  const bool byRows = std::abs(L.n.x()) >= std::abs(L.n.y());
  const int outer = byRows ? rows : cols;
  const int innerMax = byRows ? cols - 1 : rows - 1;
  const double nIn = byRows ? L.n.x() : L.n.y();
  const double nOut = byRows ? L.n.y() : L.n.x();
  const double oIn = byRows ? o.x() : o.y();
  const double oOut = byRows ? o.y() : o.x();
  const double dd = byRows ? L.n.x() : L.n.y(), da = byRows ? L.t.x() : L.t.y();
  const double invNIn = 1.0 / nIn;
  const std::ptrdiff_t innerStride = byRows ? 1 : static_cast<std::ptrdiff_t>(img.step[0]);
  const std::ptrdiff_t outerStride = byRows ? static_cast<std::ptrdiff_t>(img.step[0]) : 1;
  const std::uint8_t* base = img.ptr<std::uint8_t>(0);
  const double e = L.exclusion;
  const int stepK = std::max(1, outerStep);
  for (int k = 0; k < outer; k += stepK) {
    const double qo = k - oOut;
    const double m0 = (L.c - L.h - nOut * qo) * invNIn, m1 = (L.c + L.h - nOut * qo) * invNIn;
    int lo = ceilToInt(std::min(m0, m1) + oIn);
    int hi = floorToInt(std::max(m0, m1) + oIn);
    const bool clipped = lo < 1 || hi > innerMax - 1;
    lo = std::max(lo, 0);
    hi = std::min(hi, innerMax);
    if (lo > hi) continue;
    const double qi0 = lo - oIn;
    const double qx0 = byRows ? qi0 : qo, qy0 = byRows ? qo : qi0;
    double d0 = L.n.x() * qx0 + L.n.y() * qy0 - L.c;
    double a0 = L.t.x() * qx0 + L.t.y() * qy0;
    if (std::abs(d0) > L.h) {
      ++lo;
      d0 += dd;
      a0 += da;
    }
    if (lo > hi) continue;
    if (std::abs(d0 + (hi - lo) * dd) > L.h) --hi;
    if (lo > hi) continue;
    const std::uint8_t* px = base + k * outerStride + lo * innerStride;
    const int n = hi - lo + 1;
    auto run = [&](int j0, int j1) {
      j0 = std::max(j0, 0);
      j1 = std::min(j1, n - 1);
      if (j0 > j1) return;
      fn(px + j0 * innerStride, innerStride, j1 - j0 + 1, d0 + j0 * dd, dd, a0 + 0.5 * (j0 + j1) * da, clipped, k);
    };
    const double aEnd = a0 + (n - 1) * da;
    if (e <= 0 || std::min(a0, aEnd) >= e || std::max(a0, aEnd) <= -e) {
      run(0, n - 1);
      continue;
    }
    if (da == 0) continue;
    // The run's indices on either side of the exclusion (clamped: a tiny da puts them far out).
    const double jm = std::clamp((-e - a0) / da, -1.0, static_cast<double>(n)),
                 jp = std::clamp((e - a0) / da, -1.0, static_cast<double>(n));
    if (da > 0) {
      run(0, floorToInt(jm));
      run(ceilToInt(jp), n - 1);
    } else {
      run(ceilToInt(jm), n - 1);
      run(0, floorToInt(jp));
    }
  }
}

/// Calls fn(d, a, I) for the pixels of an 8-bit image with |d| ≤ halfW and |a| ≥ exclusion,
/// d = n·(p − o) and a = t·(p − o) (px), t = n rotated +90°: walks the image lines along whichever
/// axis is closer to n (short inner runs), every outerStep-th of them.
template <class Fn>
void walkBand(const cv::Mat& img, const Eigen::Vector2d& o, const Eigen::Vector2d& n, double halfW, double exclusion,
              Fn&& fn, int outerStep = 1) {
  const Eigen::Vector2d t(-n.y(), n.x());
  const bool byRows = std::abs(n.x()) >= std::abs(n.y());
  const int outer = byRows ? img.rows : img.cols, innerMax = byRows ? img.cols - 1 : img.rows - 1;
  const double nIn = byRows ? n.x() : n.y(), nOut = byRows ? n.y() : n.x();
  const double tIn = byRows ? t.x() : t.y(), tOut = byRows ? t.y() : t.x();
  const double oIn = byRows ? o.x() : o.y(), oOut = byRows ? o.y() : o.x();
  for (int k = 0; k < outer; k += std::max(1, outerStep)) {
    const double qo = k - oOut;
    const double m0 = (-halfW - nOut * qo) / nIn, m1 = (halfW - nOut * qo) / nIn;
    const int lo = std::max(0, static_cast<int>(std::ceil(std::min(m0, m1) + oIn)));
    const int hi = std::min(innerMax, static_cast<int>(std::floor(std::max(m0, m1) + oIn)));
    const std::uint8_t* px = byRows ? img.ptr<std::uint8_t>(k) : img.ptr<std::uint8_t>(0) + k;
    const std::size_t stride = byRows ? 1 : img.step[0];
    for (int j = lo; j <= hi; ++j) {
      const double qi = j - oIn;
      const double a = tIn * qi + tOut * qo;
      if (std::abs(a) < exclusion) continue;
      fn(nIn * qi + nOut * qo, a, static_cast<int>(px[j * stride]));
    }
  }
}

/// The band sums of Method 1 (weight = I(u, v) − background), written for speed. The band is
/// walked along its outer image lines (rows for a steep line, columns for a flat one); each outer
/// line meets the band in one contiguous pixel run in which d and a are affine in the pixel index.
/// A run is summed as integers ΣI, ΣI·r, ΣI·r² (r = index in the run) and converted once:
/// Σw·d = d_s·Σw + Δd·Σw·r, Σw·d² = d_s²·Σw + 2·d_s·Δd·Σw·r + Δd²·Σw·r² (w = I − bg; exact).
/// Bins are groups of G = round(binLen·|t_outer|) consecutive outer lines (≈ binLen px along the
/// line, same pixel count per bin as a per-pixel walk), split by the side of the intersection
/// (a < 0 / a > 0); each bin's (ā, d̄) is the exact weighted centroid of its pixels, which is all
/// the line fit needs. The interval |a| < exclusion is left out. `outerStep` > 1 visits every
/// outerStep-th outer line only (a cheaper first pass; binLen should grow by the same factor).
inline void accumulateIntensityBand(const cv::Mat& img, double background, const Eigen::Vector2d& o, const BandLine& L,
                                    double binLen, std::vector<Bin>& bins, int outerStep = 1) {
  const bool byRows = std::abs(L.n.x()) >= std::abs(L.n.y());
  const int outer = byRows ? img.rows : img.cols;
  const double oOut = byRows ? o.y() : o.x();
  const double da = byRows ? L.t.x() : L.t.y();
  const double tOut = std::abs(byRows ? L.t.y() : L.t.x());
  const int group = std::max(1, static_cast<int>(std::lround(binLen * tOut)));
  // Groups are counted from the outer line nearest the origin, clamped into the image: an origin
  // far outside (an early intersection from a wild frame) would put the group index beyond the
  // bins; the clamp only moves the groups' phase, so |g| ≤ ⌈outer/group⌉ < groupOffset.
  const int kRef = std::isfinite(oOut) ? static_cast<int>(std::clamp(oOut, 0.0, outer - 1.0) + 0.5) : 0;
  const int groupOffset = (outer + group - 1) / group + 1;
  bins.assign(2 * (2 * groupOffset + 1), Bin{});
  forEachBandRun(
      img, o, L,
      [&](const std::uint8_t* px, std::ptrdiff_t stride, int n, double ds, double dd, double aMid, bool clipped,
          int k) {
        std::int64_t s0 = 0, s1 = 0, s2 = 0;
        for (std::int64_t r = 0; r < n; ++r, px += stride) {
          const std::int64_t v = *px;
          s0 += v;
          s1 += v * r;
          s2 += v * r * r;
        }
        const double m = n;
        const double w = s0 - background * m;
        const double wr = s1 - background * (m * (m - 1) / 2);
        const double wrr = s2 - background * ((m - 1) * m * (2 * m - 1) / 6);
        const double as = aMid - 0.5 * (m - 1) * da;
        const int g = (k - kRef) >= 0 ? (k - kRef) / group : -((kRef - k + group - 1) / group);
        Bin& b = bins[2 * (g + groupOffset) + (aMid > 0 ? 1 : 0)];
        b.clipped |= clipped;
        b.w += w;
        b.wa += as * w + da * wr;
        b.wd += ds * w + dd * wr;
        b.wdd += ds * ds * w + 2 * ds * dd * wr + dd * dd * wrr;
        b.count += n;
      },
      outerStep);
}

/// Sums over the accepted bins (for the profile width).
struct BandSums {
  double w = 0, wd = 0, wdd = 0;
  double sd() const { return w > 0 ? std::sqrt(std::max(0.0, wdd / w - (wd / w) * (wd / w))) : 0.0; }
};

/// Bins → points (ā, d̄, |W|); drops clipped, sparse and faint bins. With `signedWeights` the
/// bin's weight sign is taken out (checker: the lit side flips at the corner).
inline BandSums binPoints(const std::vector<Bin>& bins, double expectCount, std::vector<BinPoint>& out,
                          bool signedWeights = false) {
  out.clear();
  BandSums s;
  std::vector<double> ws;
  ws.reserve(bins.size());
  out.reserve(bins.size());
  auto mag = [&](const Bin& b) { return signedWeights ? std::abs(b.w) : b.w; };
  for (const Bin& b : bins)
    if (!b.clipped && b.count >= 0.6 * expectCount && mag(b) > 0) ws.push_back(mag(b));
  if (ws.empty()) return s;
  std::nth_element(ws.begin(), ws.begin() + ws.size() / 2, ws.end());
  const double med = ws[ws.size() / 2];
  for (const Bin& b : bins) {
    if (b.clipped || b.count < 0.6 * expectCount || !(mag(b) > 0.25 * med)) continue;
    out.push_back({b.wa / b.w, b.wd / b.w, mag(b)});
    const double sg = b.w < 0 ? -1.0 : 1.0;
    s.w += sg * b.w;
    s.wd += sg * b.wd;
    s.wdd += sg * b.wdd;
  }
  return s;
}

/// Joint perpendicular-constrained weighted LS of both lines' bin points, linearised about the
/// current lines: d̄ = Δc_line + δ·ā (δ: common small rotation, eq. 4.11 with the constraint
/// built in). One round of outlier rejection (5 robust σ, at least 0.05 px). A bin's weight is
/// capped at kWeightCap × its line's median: a bright spot on a line (a distractor, a reflection)
/// makes a bin many times heavier than the line's own light can, and at the end of a line such a
/// bin turned the whole fit before the rejection could see it (held-out-style frame: 0.005 rad,
/// 0.6 px; the points' own lines were perpendicular to 1e-5).
struct JointFit {
  Eigen::Vector3d sol = Eigen::Vector3d::Zero();  // Δc_A, Δc_B, δ
  double rms = 0;
  int rejected = 0;
  std::vector<char> keepA, keepB;
  bool ok = false;
};

/// The joint fit's weight cap of one line: kWeightCap × the line's median weight (see JointFit).
inline double jointFitWeightCap(const std::vector<BinPoint>& ps) {
  constexpr double kWeightCap = 3.0;
  std::vector<double> w;
  w.reserve(ps.size());
  for (const BinPoint& p : ps) w.push_back(p.w);
  if (w.empty()) return 0.0;
  std::nth_element(w.begin(), w.begin() + w.size() / 2, w.end());
  return kWeightCap * w[w.size() / 2];
}

/// Covariance of the joint fit's (Δc_A, Δc_B, δ). Model: d_i = c_L + δ·a_i + e_i with independent
/// e_i, Var e_i = σ_L²/ω_i, ω_i the point's own weight (the bin's Fisher information 1/Var s for the
/// profile fits; its light Σ(I − bg) for the band centroid, ∝ 1/Var to first order), σ_L² one
/// scale per line L. The fit uses w_i = min(ω_i, cap_L), rows x_i = (1, 0, a_i) on line A and
/// (0, 1, a_i) on line B, N = Σ w_i·x_i·x_iᵀ. The weighted LS ĉ = N⁻¹·Σ w_i·x_i·d_i has the
/// sandwich covariance
///   Cov ĉ = N⁻¹·(Σ_L σ_L²·Σ_{i∈L} w_i²/ω_i·x_i·x_iᵀ)·N⁻¹     (= σ²·N⁻¹ when no weight is capped
///                                                              and σ_A = σ_B = σ).
/// σ_L² from the residuals r_i = d_i − ĉ_L − δ̂·a_i of the kept points, taken over blocks of
/// kBlock consecutive points along the line (the points in along-line order on each side of the
/// intersection, as the band and profile passes produce them): with W_b = Σ_b ω_i and r̄_b the
/// ω-weighted block mean, σ̂_L² = Σ_b W_b·r̄_b² / (blocks − 1.5) (each line carries its offset and
/// half the rotation). For independent e_i this is unbiased like Σ ω·r² / (n − 1.5); the blocks
/// (24 px of line) average out what varies faster along the line than the fit can follow — the
/// LCD's stripes and rows (a period of ~7 px) beating with the bins — which moves single bins
/// but not the line. Fewer than 4 blocks: the points' own residuals. `minScale` floors σ̂_L².
/// The along-line origin a = 0 is the current intersection, so Cov ĉ carries the correlation of
/// the offsets with δ that an off-centre point distribution gives.
/// `halfSteps`: each line's points had a step h_L·sign(a) fitted and removed (the checker's
/// clipped edges, removeHalfStep). h_L is then a parameter of the same fit, strongly correlated
/// with δ (Σ a·sign(a) = Σ|a|): the rows gain sign(a) columns, x_i = (1, 0, a_i, sign a_i, 0) on A
/// and (0, 1, a_i, 0, sign a_i) on B, 2.5 parameters per line in σ_L², and the result is the
/// (Δc_A, Δc_B, δ) block of the 5 × 5 sandwich.
inline Eigen::Matrix3d jointFitCovariance(const std::vector<BinPoint>& ptsA, const std::vector<BinPoint>& ptsB,
                                          const std::vector<char>& keepA, const std::vector<char>& keepB,
                                          const Eigen::Vector3d& sol, double minScale = 0, bool halfSteps = false) {
  using Matrix5d = Eigen::Matrix<double, 5, 5>;
  using Vector5d = Eigen::Matrix<double, 5, 1>;
  // Blocks of 24 px; 48 px on clipped edges (halfSteps): there each half's bloom follows the lit
  // side's brightness next to the edge (the mura of the stripes and rows along it, the vignetting),
  // which varies over longer stretches of the line than the texture beating the bins does.
  const int kBlock = halfSteps ? 12 : 6;
  const double cap[2] = {jointFitWeightCap(ptsA), jointFitWeightCap(ptsB)};
  Eigen::Matrix3d n = Eigen::Matrix3d::Zero(), m = Eigen::Matrix3d::Zero();
  Matrix5d n5 = Matrix5d::Zero(), m5 = Matrix5d::Zero();
  int count = 0;
  auto add = [&](const std::vector<BinPoint>& ps, const std::vector<char>& keep, int which) {
    double chi2 = 0, chi2Blocks = 0, sw = 0, swr = 0;
    int kept = 0, blocks = 0, inBlock = 0;
    bool side = false;
    // Σ w·x·xᵀ and Σ w²/ω·x·xᵀ of x = (1, 0, a) or (0, 1, a): per line Σ·1, Σ·a, Σ·a².
    double n0 = 0, n1 = 0, n2 = 0, m0 = 0, m1 = 0, m2 = 0;
    Matrix5d mLine = Matrix5d::Zero();
    for (std::size_t i = 0; i < ps.size(); ++i) {
      if (!keep[i] || !(ps[i].w > 0)) continue;
      const double om = ps[i].w, w = std::min(om, cap[which]), a = ps[i].a, v = w * w / om;
      if (halfSteps) {
        Vector5d x = Vector5d::Zero();
        x(which) = 1, x(2) = a, x(3 + which) = a < 0 ? -1 : 1;
        n5 += w * x * x.transpose();
        mLine += v * x * x.transpose();
      }
      n0 += w;
      n1 += w * a;
      n2 += w * a * a;
      m0 += v;
      m1 += v * a;
      m2 += v * a * a;
      const double r = ps[i].d - sol[which] - sol[2] * ps[i].a;
      chi2 += om * r * r;
      ++kept;
      // Blocks of kBlock consecutive points on one side of the intersection (the bins come in
      // along-line order on each side); an incomplete block is dropped.
      if (inBlock > 0 && (ps[i].a > 0) != side) sw = swr = 0, inBlock = 0;
      side = ps[i].a > 0;
      sw += om;
      swr += om * r;
      if (++inBlock == kBlock) {
        chi2Blocks += swr * swr / sw;
        ++blocks;
        sw = swr = 0;
        inBlock = 0;
      }
    }
    count += kept;
    // Each line's offset and half the rotation come from its own points: 1.5 parameters per line.
    const double par = halfSteps ? 2.5 : 1.5;
    const double s2 =
        blocks >= 4 ? chi2Blocks / (blocks - par) : (kept > par + 1 ? chi2 / (static_cast<double>(kept) - par) : 0.0);
    const double sc = std::max(minScale, s2);
    m5 += sc * mLine;
    n(which, which) += n0;
    n(which, 2) += n1;
    n(2, which) += n1;
    n(2, 2) += n2;
    m(which, which) += sc * m0;
    m(which, 2) += sc * m1;
    m(2, which) += sc * m1;
    m(2, 2) += sc * m2;
  };
  add(ptsA, keepA, 0);
  add(ptsB, keepB, 1);
  if (count <= 3) return Eigen::Matrix3d::Zero();
  if (halfSteps) {
    const Matrix5d ni5 = n5.inverse();
    const Matrix5d c5 = ni5 * m5 * ni5;
    const Eigen::Matrix3d c = c5.topLeftCorner<3, 3>();
    return c.allFinite() ? Eigen::Matrix3d(0.5 * (c + c.transpose())) : Eigen::Matrix3d::Zero();
  }
  const Eigen::Matrix3d ni = n.inverse();
  const Eigen::Matrix3d c = ni * m * ni;
  return c.allFinite() ? Eigen::Matrix3d(0.5 * (c + c.transpose())) : Eigen::Matrix3d::Zero();
}

/// The joint fit's covariance carried to the pose: the intersection moved by Δc_A·n_A + Δc_B·n_B
/// and θ by δ (n_A = (−sin θ, cos θ), n_B = (−cos θ, −sin θ), θ line A's direction), so with
/// J = [n_A n_B 0; 0 0 1] the covariance of (x, y, θ) is J·Cov ĉ·Jᵀ (px², px·rad, rad²).
inline Eigen::Matrix3d poseCovariance(const Eigen::Matrix3d& cov, double theta) {
  Eigen::Matrix3d j = Eigen::Matrix3d::Zero();
  j(0, 0) = -std::sin(theta);
  j(1, 0) = std::cos(theta);
  j(0, 1) = -std::cos(theta);
  j(1, 1) = -std::sin(theta);
  j(2, 2) = 1;
  const Eigen::Matrix3d c = j * cov * j.transpose();
  return 0.5 * (c + c.transpose());  // exactly symmetric (the product is only to rounding)
}

/// σ of the pose's LCD µm coordinates and θ from pe.covPx. (xUm, yUm) = s·R(−θ)·(p − c) (c the
/// principal point, s = LCD µm per image px) has the Jacobian G = s·[R(−θ), R(−θ)·K·(p − c)] in
/// (x, y, θ), K = [0 1; −1 0] (∂R(−θ)/∂θ = R(−θ)·K); Cov_µm = G·covPx·Gᵀ.
inline void setPoseSigmas(PoseEstimate& pe, const Eigen::Vector2d& principalPoint, double umPerPx) {
  const Eigen::Matrix2d r = rotation(-pe.thetaRad);
  Eigen::Matrix2d k;
  k << 0, 1, -1, 0;
  Eigen::Matrix<double, 2, 3> g;
  g.leftCols<2>() = umPerPx * r;
  g.col(2) = umPerPx * (r * k * (Eigen::Vector2d(pe.xPx, pe.yPx) - principalPoint));
  const Eigen::Matrix2d c = g * pe.covPx * g.transpose();
  pe.sigmaXUm = std::sqrt(std::max(0.0, c(0, 0)));
  pe.sigmaYUm = std::sqrt(std::max(0.0, c(1, 1)));
  pe.sigmaThetaRad = std::sqrt(std::max(0.0, pe.covPx(2, 2)));
}

/// Covariance (x, y, θ) of a line pair fitted to plain points (the dissertation's transition
/// centroids or edges, unit weights): the points in the final lines' frame (a along, d across,
/// origin the intersection x0, line A's direction θ_A, line B's +90°) through jointFitCovariance
/// about the fitted lines (Δc = δ = 0), then poseCovariance.
inline Eigen::Matrix3d pointLinesCovariance(const std::vector<Eigen::Vector2d>& ds1,
                                            const std::vector<Eigen::Vector2d>& ds2, const Eigen::Vector2d& x0,
                                            double thetaA) {
  const Eigen::Vector2d tA(std::cos(thetaA), std::sin(thetaA)), tB(-tA.y(), tA.x());
  std::vector<BinPoint> a, b;
  for (const auto& p : ds1) a.push_back({tA.dot(p - x0), tB.dot(p - x0), 1.0});
  for (const auto& p : ds2) b.push_back({tB.dot(p - x0), -tA.dot(p - x0), 1.0});
  const std::vector<char> ka(a.size(), 1), kb(b.size(), 1);
  return poseCovariance(jointFitCovariance(a, b, ka, kb, Eigen::Vector3d::Zero()), thetaA);
}

inline JointFit jointPerpendicularFit(const std::vector<BinPoint>& ptsA, const std::vector<BinPoint>& ptsB) {
  JointFit f;
  f.keepA.assign(ptsA.size(), 1);
  f.keepB.assign(ptsB.size(), 1);
  const double cap[2] = {jointFitWeightCap(ptsA), jointFitWeightCap(ptsB)};
  for (int round = 0; round < 2; ++round) {
    // Normal equations of the rows (1, 0, a) for A and (0, 1, a) for B: per line Σw, Σw·a, Σw·d,
    // and over both Σw·a², Σw·a·d.
    double sw1[2] = {0, 0}, swa[2] = {0, 0}, swd[2] = {0, 0}, swaa = 0, swad = 0;
    auto add = [&](const std::vector<BinPoint>& ps, const std::vector<char>& keep, int which) {
      for (std::size_t i = 0; i < ps.size(); ++i) {
        if (!keep[i]) continue;
        const double w = std::min(ps[i].w, cap[which]), wa = w * ps[i].a;
        sw1[which] += w;
        swa[which] += wa;
        swd[which] += w * ps[i].d;
        swaa += wa * ps[i].a;
        swad += wa * ps[i].d;
      }
    };
    add(ptsA, f.keepA, 0);
    add(ptsB, f.keepB, 1);
    Eigen::Matrix3d ata;
    ata << sw1[0], 0, swa[0], 0, sw1[1], swa[1], swa[0], swa[1], swaa;
    const Eigen::Vector3d aty(swd[0], swd[1], swad);
    f.sol = ata.ldlt().solve(aty);
    if (!f.sol.allFinite()) return f;
    std::vector<double> res;
    res.reserve(ptsA.size() + ptsB.size());
    double ss = 0, sw = 0;
    auto collect = [&](const std::vector<BinPoint>& ps, const std::vector<char>& keep, double c, int which) {
      for (std::size_t i = 0; i < ps.size(); ++i) {
        if (!keep[i]) continue;
        const double r = ps[i].d - c - f.sol[2] * ps[i].a, w = std::min(ps[i].w, cap[which]);
        res.push_back(std::abs(r));
        ss += w * r * r;
        sw += w;
      }
    };
    collect(ptsA, f.keepA, f.sol[0], 0);
    collect(ptsB, f.keepB, f.sol[1], 1);
    f.rms = std::sqrt(ss / sw);
    if (round == 1 || res.empty()) break;
    std::nth_element(res.begin(), res.begin() + res.size() / 2, res.end());
    const double cut = std::max(0.05, 5.0 * 1.4826 * res[res.size() / 2]);
    auto reject = [&](const std::vector<BinPoint>& ps, std::vector<char>& keep, double c) {
      for (std::size_t i = 0; i < ps.size(); ++i)
        if (std::abs(ps[i].d - c - f.sol[2] * ps[i].a) > cut) {
          keep[i] = 0;
          ++f.rejected;
        }
    };
    reject(ptsA, f.keepA, f.sol[0]);
    reject(ptsB, f.keepB, f.sol[1]);
  }
  f.ok = true;
  return f;
}

/// The dissertation's step 2 on two point sets: eq. 4.11 fitted by fitPerpendicularLines in a
/// frame rotated so the lines lie near ±45° (a rotation leaves the problem unchanged and keeps
/// y = a0 + a1·x well posed for any θ); θ_A is DS1's direction in the image.
struct DissertationLines {
  Eigen::Vector2d intersection = Eigen::Vector2d::Zero();
  double thetaA = 0;
  double rmsPx = 0;
  int iterations = 0;
  bool converged = false;
  bool valid = false;
};

inline DissertationLines fitDissertationLines(const std::vector<Eigen::Vector2d>& ds1,
                                              const std::vector<Eigen::Vector2d>& ds2, double thetaGuess,
                                              const Eigen::Vector2d& origin, int maxIterations, double epsilon) {
  DissertationLines out;
  const double rot = kPi / 4 - thetaGuess;
  const Eigen::Matrix2d r = rotation(rot);
  LineSums s1, s2;
  for (const auto& p : ds1) {
    const Eigen::Vector2d q = r * (p - origin);
    s1.add(q.x(), q.y());
  }
  for (const auto& p : ds2) {
    const Eigen::Vector2d q = r * (p - origin);
    s2.add(q.x(), q.y());
  }
  const PerpendicularLineFit fit = fitPerpendicularLines(s1, s2, maxIterations, epsilon);
  if (!fit.valid) return out;
  out.intersection = origin + rotation(-rot) * fit.intersection();
  const double m1 = fit.converged ? fit.a1 : fit.m1, b1 = fit.converged ? fit.a0 : fit.b1;
  const double m2 = fit.converged ? -1.0 / fit.a1 : fit.m2, b2 = fit.converged ? fit.a2 : fit.b2;
  out.thetaA = std::atan(m1) - rot;
  double ss = 0;
  for (const auto& p : ds1) {
    const Eigen::Vector2d q = r * (p - origin);
    ss += std::pow(q.y() - b1 - m1 * q.x(), 2) / (1 + m1 * m1);
  }
  for (const auto& p : ds2) {
    const Eigen::Vector2d q = r * (p - origin);
    ss += std::pow(q.y() - b2 - m2 * q.x(), 2) / (1 + m2 * m2);
  }
  out.rmsPx = std::sqrt(ss / static_cast<double>(std::max<std::size_t>(1, ds1.size() + ds2.size())));
  out.iterations = fit.iterations;
  out.converged = fit.converged;
  out.valid = out.intersection.allFinite();
  return out;
}

}  // namespace mtp::detail
