#include "CheckerClippedEdge.h"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <limits>
#include <numbers>
#include <optional>
#include <vector>

#include "EstimatorInternals.h"
#include "StandardNormal.h"

namespace mtp::detail {
namespace {

constexpr double kBinPx = 0.25;  // bin width across the edge, px

/// The pixel aperture (unit square) projected on the edge normal: box(cw) ∗ box(sw) (cw ≥ sw),
/// and optionally the 1 px box the profile is averaged over (`smooth`, see fitClippedStripeEdge).
struct Aperture {
  double cw = 1, sw = 0;
  bool smooth = false;
};

/// Step H(u − a) through N(0, σ²) and the aperture: Φ((u − a)/σ) box-averaged over cw, sw (and 1).
/// The short box sw (≤ 0.71 px) enters as its variance sw²/12 added to σ² (its fourth cumulant,
/// −sw⁴/120, is < 0.1 % of σ⁴ for σ ≥ 0.5 px): two boxes stay, four Φ₂ terms instead of eight Φ₃.
/// With σₑ² = σ² + sw²/12, z = (x ± …)/σₑ and Φ's antiderivatives Φ₁ = zΦ + φ, Φ₂ = ((z² + 1)Φ +
/// zφ)/2 (unit σ) the value is σₑ/cw·ΣΦ₁(z) (σₑ²/cw·ΣΦ₂ smoothed);
/// `dx`, `ds` (if given) receive ∂/∂x = ΣΦ/cw (σₑ/cw·ΣΦ₁) and ∂/∂σ = σ/σₑ·Σφ/cw (σ/cw·ΣΦ), from
/// Φ₁′ = Φ, Φ₂′ = Φ₁, ∂(σₑΦ₁(x/σₑ))/∂σₑ = φ and ∂(σₑ²Φ₂(x/σₑ))/∂σₑ = σₑΦ.
double blurredStep(double x, double sigma, const Aperture& ap, double* dx = nullptr, double* ds = nullptr) {
  const double hc = 0.5 * ap.cw, hb = ap.smooth ? 0.5 : 0.0;
  const double se = std::sqrt(sigma * sigma + ap.sw * ap.sw / 12);
  const bool far = x - hc - hb > 6 * se || x + hc + hb < -6 * se;
  if (far) {
    if (dx) *dx = 0, *ds = 0;
    return x > 0 ? 1 : 0;
  }
  const double is = 1 / se;
  if (!ap.smooth) {
    double c0, p0, c1, p1;
    const double z0 = (x + hc) * is, z1 = (x - hc) * is;
    StandardNormal::eval(z0, c0, p0);
    StandardNormal::eval(z1, c1, p1);
    if (dx) *dx = (c0 - c1) / ap.cw, *ds = sigma * is * (p0 - p1) / ap.cw;
    return se / ap.cw * ((z0 * c0 + p0) - (z1 * c1 + p1));
  }
  double v = 0, d1 = 0, d0 = 0;
  const double off[4] = {hc + hb, hc - hb, -hc + hb, -hc - hb}, sgn[4] = {1, -1, -1, 1};
  for (int i = 0; i < 4; ++i) {
    double c, p;
    const double z = (x + off[i]) * is;
    StandardNormal::eval(z, c, p);
    v += sgn[i] * 0.5 * ((z * z + 1) * c + z * p);  // Φ₂
    d1 += sgn[i] * (z * c + p);                     // Φ₁
    d0 += sgn[i] * c;                               // Φ
  }
  if (dx) *dx = se / ap.cw * d1, *ds = sigma / ap.cw * d0;
  return se * se / ap.cw * v;
}

constexpr int kRowPhases = 16;

struct EdgeBin {
  double d = 0;                            // mean d of the bin's pixels
  double y = 0;                            // mean DN
  double w = 0;                            // pixel count
  int sign = 1;                            // +1: lit side at d > e
  int index = 0;                           // bin index across the band
  std::array<double, kRowPhases> phase{};  // its pixels per row phase (along the edge)
};

/// Row factor per phase: the rows' aperture (fill f_r, boundaries at multiples of the period
/// from the corner) through the blur and pixel aperture, over its mean.
std::array<double, kRowPhases> rowFactors(double rowP, double rowFill, double sigma, const Aperture& ap) {
  std::array<double, kRowPhases> r{};
  double mean = 0;
  for (int q = 0; q < kRowPhases; ++q) {
    const double y = (q + 0.5) / kRowPhases * rowP;
    for (int m = -3; m <= 3; ++m)
      r[q] += blurredStep(y - (m + 0.5 * (1 - rowFill)) * rowP, sigma, ap) -
              blurredStep(y - (m + 0.5 * (1 + rowFill)) * rowP, sigma, ap);
    mean += r[q] / kRowPhases;
  }
  for (double& v : r) v = mean > 0 ? v / mean : 1;
  return r;
}

/// Model columns (1, α-, β-, γ-stripes) at d for edge e and blur s; see the header. `ce`, `cs`
/// (if given): their derivatives in e and s.
void columns(const EdgeBin& b, double e, double s, double pitch, double fill, int nStripes, const Aperture& ap,
             Eigen::Vector4d& col, Eigen::Vector4d* ce = nullptr, Eigen::Vector4d* cs = nullptr) {
  const double third = pitch / 3, u = b.sign * (b.d - e);
  col.setZero();
  col[0] = 1;
  if (ce) ce->setZero(), cs->setZero();
  for (int j = 0; j < nStripes; ++j) {
    const double a0 = (j + 0.5 * (1 - fill)) * third, a1 = (j + 0.5 * (1 + fill)) * third;
    // Lit on +d: α β γ α …; lit on −d (mirror): γ β α γ …
    const int k = j % 3;
    const int idx = 1 + (b.sign > 0 ? k : 2 - k);
    if (!ce) {
      col[idx] += blurredStep(u - a0, s, ap) - blurredStep(u - a1, s, ap);
      continue;
    }
    double dx0, ds0, dx1, ds1;
    col[idx] += blurredStep(u - a0, s, ap, &dx0, &ds0) - blurredStep(u - a1, s, ap, &dx1, &ds1);
    (*ce)[idx] -= b.sign * (dx0 - dx1);  // ∂u/∂e = −sign
    (*cs)[idx] += ds0 - ds1;
  }
}

/// The bins' model columns at (e, s), the stripes' light of each bin scaled by the mean row factor
/// of its pixels (`rows`: period, fill; period 0: off; a bin may hold few row phases when the pixel
/// grid beats with the rows), and with `derivatives` their derivatives in e and s (the row factors'
/// in s by a forward difference of 1e-4 px).
struct Design {
  std::vector<Eigen::Vector4d> c, ce, cs;
};
void design(const std::vector<EdgeBin>& bins, double e, double s, double pitch, double fill, int nStripes,
            const Aperture& ap, const Eigen::Vector2d& rows, bool derivatives, Design& D) {
  const std::size_t n = bins.size();
  D.c.resize(n);
  D.ce.resize(derivatives ? n : 0);
  D.cs.resize(derivatives ? n : 0);
  const bool rowModel = rows[0] > 0;
  constexpr double hs = 1e-4;
  const Aperture apRows{ap.cw, ap.sw, false};
  const std::array<double, kRowPhases> rf =
      rowModel ? rowFactors(rows[0], rows[1], s, apRows) : std::array<double, kRowPhases>{};
  const std::array<double, kRowPhases> rfs =
      rowModel && derivatives ? rowFactors(rows[0], rows[1], s + hs, apRows) : std::array<double, kRowPhases>{};
  for (std::size_t i = 0; i < n; ++i) {
    columns(bins[i], e, s, pitch, fill, nStripes, ap, D.c[i], derivatives ? &D.ce[i] : nullptr,
            derivatives ? &D.cs[i] : nullptr);
    if (!rowModel) continue;
    double num = 0, nums = 0, den = 0;
    for (int q = 0; q < kRowPhases; ++q)
      num += bins[i].phase[q] * rf[q], nums += bins[i].phase[q] * rfs[q], den += bins[i].phase[q];
    if (!(den > 0)) continue;
    const double f = num / den;
    if (derivatives) {
      D.ce[i].tail<3>() *= f;
      D.cs[i].tail<3>() = D.cs[i].tail<3>() * f + D.c[i].tail<3>() * ((nums - num) / den / hs);
    }
    D.c[i].tail<3>() *= f;
  }
}

/// Weighted residuals of the linear (D, α, β, γ) solution for the bins' columns; returns Σ w·r².
double solveLinear(const std::vector<EdgeBin>& bins, const std::vector<Eigen::Vector4d>& cols, Eigen::VectorXd* res,
                   Eigen::Vector4d* lin, const Eigen::Vector3d* ratios) {
  Eigen::Matrix4d N = Eigen::Matrix4d::Zero();
  Eigen::Vector4d r = Eigen::Vector4d::Zero();
  for (std::size_t i = 0; i < bins.size(); ++i) {
    N += bins[i].w * cols[i] * cols[i].transpose();
    r += bins[i].w * bins[i].y * cols[i];
  }
  // β (the second stripe on both sides) is free within 0.5…2× the mean of α and γ (the LCD's
  // stripes differ by less than that in the camera's response); beyond, or when the feet do not
  // tell it apart from D and the first stripes, it is tied to (α + γ)/2.
  Eigen::Matrix4d Nf = N;
  Nf.diagonal() += Eigen::Vector4d::Constant(1e-12 * Nf.trace());
  Eigen::Vector4d x = Nf.ldlt().solve(r);
  const double mid = 0.5 * (x[1] + x[3]);
  if (ratios) {
    // Weights measured (stripeWeightsFromRowFeet): (D, g) with (α, β, γ) = g·ratios.
    Eigen::Matrix<double, 4, 2> T = Eigen::Matrix<double, 4, 2>::Zero();
    T(0, 0) = 1, T.block<3, 1>(1, 1) = *ratios;
    Eigen::Matrix2d Nt = T.transpose() * N * T;
    Nt.diagonal() += Eigen::Vector2d::Constant(1e-12 * Nt.trace());
    x = T * Nt.ldlt().solve(T.transpose() * r);
  } else if (!(x[1] > 0 && x[3] > 0 && x[2] > 0.5 * mid && x[2] < 2 * mid)) {
    Eigen::Matrix<double, 4, 3> T = Eigen::Matrix<double, 4, 3>::Zero();  // (D, α, γ) → (D, α, β, γ)
    T(0, 0) = 1, T(1, 1) = 1, T(2, 1) = 0.5, T(2, 2) = 0.5, T(3, 2) = 1;
    Eigen::Matrix3d Nt = T.transpose() * N * T;
    Nt.diagonal() += Eigen::Vector3d::Constant(1e-12 * Nt.trace());
    x = T * Nt.ldlt().solve(T.transpose() * r);
  }
  if (lin) *lin = x;
  double ss = 0;
  if (res) res->resize(static_cast<Eigen::Index>(bins.size()));
  for (std::size_t i = 0; i < bins.size(); ++i) {
    const double ri = std::sqrt(bins[i].w) * (bins[i].y - cols[i].dot(x));
    if (res) (*res)[static_cast<Eigen::Index>(i)] = ri;
    ss += ri * ri;
  }
  return ss;
}

constexpr double kSegPx = 16;  // along-edge segment length, px

/// The lit and dark ends of a band per along-edge segment of kSegPx: [half (a > 0)][segment][end]
/// Σ I and count over d < −halfW/2 (end 0) and d > halfW/2 (end 1).
struct SegmentEnds {
  int nSeg = 0;
  double halfW = 0;
  std::vector<double> sum, cnt;
  SegmentEnds(const cv::Mat& img, double hw)
      : nSeg(static_cast<int>(std::hypot(img.cols, img.rows) / kSegPx) + 2),
        halfW(hw),
        sum(4 * nSeg, 0.0),
        cnt(4 * nSeg, 0.0) {}
  int segment(double a) const { return std::min(nSeg - 1, static_cast<int>(std::abs(a) / kSegPx)); }
  void add(double d, double a, int I) {
    if (std::abs(d) < 0.5 * halfW) return;
    const int k = ((a > 0) * nSeg + segment(a)) * 2 + (d > 0);
    sum[k] += I, cnt[k] += 1;
  }
  /// Per half, the segments where the edge is there: the lit end (the half's brighter end) at
  /// least 80 % of the way from the half's dark end to its segments' median lit end. Past an outer
  /// corner of the 2×2 checker (a square that ends within the frame) both sides are dark and the
  /// square's other side crosses the band: such feet gave the stripe weights of a strongly
  /// clipped frame 20 % off and its stripe edge 0.14 px.
  std::array<std::vector<char>, 2> present() const {
    std::array<std::vector<char>, 2> keep{std::vector<char>(nSeg, 1), std::vector<char>(nSeg, 1)};
    for (int h = 0; h < 2; ++h) {
      double tot[2] = {0, 0}, n2[2] = {0, 0};
      for (int sg = 0; sg < nSeg; ++sg)
        for (int e = 0; e < 2; ++e) tot[e] += sum[(h * nSeg + sg) * 2 + e], n2[e] += cnt[(h * nSeg + sg) * 2 + e];
      if (!(n2[0] > 0 && n2[1] > 0)) continue;
      const int lit = tot[1] / n2[1] > tot[0] / n2[0] ? 1 : 0;
      const double dark = tot[1 - lit] / n2[1 - lit];
      std::vector<double> lits;
      for (int sg = 0; sg < nSeg; ++sg) {
        const int k = (h * nSeg + sg) * 2 + lit;
        if (cnt[k] >= 8) lits.push_back(sum[k] / cnt[k]);
      }
      if (lits.size() < 3) continue;
      std::nth_element(lits.begin(), lits.begin() + lits.size() / 2, lits.end());
      const double floor = dark + 0.8 * (lits[lits.size() / 2] - dark);
      for (int sg = 0; sg < nSeg; ++sg) {
        const int k = (h * nSeg + sg) * 2 + lit;
        if (cnt[k] >= 8 && sum[k] / cnt[k] < floor) keep[h][sg] = 0;
      }
    }
    return keep;
  }
};

/// The stripe weights (α, β, γ: the stripes from the edge e into +n, over their mean) from the
/// row edge's unclipped feet. There the light is D + F(d)·Σ_k w_k·S_k(x), d across the row edge,
/// x = n·(p − e) along it and S_k the k-th stripe's aperture (period P, fill f, centred in its
/// third) through the blur and the pixel aperture: the rows' light below clipping still shows
/// the stripes' weights, which the clipped lit side no longer does. Per ¼ px bin of d (levels 15…75 %
/// of the way to 255, no pixel at 255) a linear fit of c₀, c₁, c₂ (and their slopes in d) above the
/// dark level; c/mean(c) pooled with weight mean(c)². Empty when too little of the feet is seen or
/// the weights come out implausible.
std::optional<Eigen::Vector3d> stripeWeightsFromRowFeet(const cv::Mat& img, const ClippedEdgeInput& in, double e,
                                                        double pitch, double sigma) {
  const Eigen::Vector2d n = in.n.normalized(), nRow(-n.y(), n.x());
  const Eigen::Vector2d o = in.x0 + e * n;  // on the stripe edge and the row edge
  const double halfW = std::clamp(4 * sigma + 4, 8.0, 14.0), third = pitch / 3;
  const Aperture ap{std::max(std::abs(n.x()), std::abs(n.y())), std::min(std::abs(n.x()), std::abs(n.y()))};
  constexpr int kPh = 256;
  std::vector<Eigen::Vector3d> S(kPh);
  for (int q = 0; q < kPh; ++q) {
    const double u = (q + 0.5) / kPh * pitch;
    for (int k = 0; k < 3; ++k) {
      double v = 0;
      for (int m = -3; m <= 3; ++m)
        v += blurredStep(u - (3 * m + k + 0.5 * (1 - in.stripeFill)) * third, sigma, ap) -
             blurredStep(u - (3 * m + k + 0.5 * (1 + in.stripeFill)) * third, sigma, ap);
      S[q][k] = v;
    }
  }
  constexpr double kDBin = 0.25;
  const int nb = static_cast<int>(2 * halfW / kDBin);
  using Vec6 = Eigen::Matrix<double, 6, 1>;
  struct Acc {
    Eigen::Matrix<double, 6, 6> N = Eigen::Matrix<double, 6, 6>::Zero();
    Vec6 r = Vec6::Zero(), s = Vec6::Zero();  // Σ x·I, Σ x
    double si = 0, count = 0;
    int sat = 0;
  };
  std::array<std::vector<Acc>, 2> acc{std::vector<Acc>(nb), std::vector<Acc>(nb)};  // [x < 0, x > 0]
  // walkBand's a runs along nRow rotated +90° = −n, so x = −a.
  SegmentEnds ends(img, halfW);
  walkBand(img, o, nRow, halfW, in.exclusion, [&](double d, double a, int I) { ends.add(d, a, I); });
  const auto present = ends.present();
  walkBand(img, o, nRow, halfW, in.exclusion, [&](double d, double a, int I) {
    const int bi = static_cast<int>(std::floor((d + halfW) / kDBin));
    if (bi < 0 || bi >= nb || !present[a > 0][ends.segment(a)]) return;
    double ph = -a / pitch;
    ph -= std::floor(ph);
    const Eigen::Vector3d& sk = S[std::min(kPh - 1, static_cast<int>(ph * kPh))];
    const double dd = (d + halfW) / kDBin - bi - 0.5;  // within the bin, in bins
    Vec6 x;
    x << sk, dd * sk;
    Acc& b = acc[-a > 0][bi];
    b.N += x * x.transpose();
    b.r += I * x;
    b.s += x;
    b.si += I, b.count += 1, b.sat += I >= 255;
  });
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double wsum = 0;
  int used = 0;
  for (int h = 0; h < 2; ++h) {
    double lo = 0, nLo = 0, hi = 0, nHi = 0;
    for (int i = 0; i < nb; ++i) {
      const Acc& b = acc[h][i];
      if (i < nb / 4) lo += b.si, nLo += b.count;
      if (i >= nb - nb / 4) hi += b.si, nHi += b.count;
    }
    if (nLo < 20 || nHi < 20) continue;
    const double dark = std::min(lo / nLo, hi / nHi), span = 255 - dark;
    for (int i = 0; i < nb; ++i) {
      const Acc& b = acc[h][i];
      if (b.count < 30 || b.sat > 0) continue;
      const double y = b.si / b.count;
      if (y < dark + 0.15 * span || y > dark + 0.75 * span) continue;
      // D is the dark side's level: with it free, D and the stripes' common part are nearly
      // collinear (S₀ + S₁ + S₂ is flat once the blur removes the black matrix). The foot's level
      // F varies across the bin: S_k·δd carry its slope (the pixel grid can tie δd to the phase).
      Eigen::Matrix<double, 6, 6> N = b.N;
      N.diagonal() += Vec6::Constant(1e-12 * N.trace());
      const Eigen::Vector3d c = N.ldlt().solve(b.r - dark * b.s).head<3>();
      const double mean = c.mean();
      if (!(mean > 0) || !c.allFinite()) continue;
      const double w = mean * mean;
      sum += w * c / mean;
      wsum += w;
      ++used;
    }
  }
  if (used < 4 || !(wsum > 0)) return std::nullopt;
  const Eigen::Vector3d ratios = sum / wsum;
  if (!(ratios.minCoeff() > 0.3 && ratios.maxCoeff() < 3)) return std::nullopt;
  return ratios;
}
}  // namespace

ClippedEdgeFit fitClippedStripeEdge(const cv::Mat& img, const ClippedEdgeInput& in) {
  ClippedEdgeFit out;
  const Eigen::Vector2d n = in.n.normalized(), t(-n.y(), n.x());
  const double halfW = std::clamp(4 * in.sigmaPx + 4, 8.0, 14.0);
  const int nb = static_cast<int>(2 * halfW / kBinPx);
  struct Acc {
    double sd = 0, si = 0, count = 0;
    int sat = 0;
  };
  std::array<std::vector<Acc>, 2> acc{std::vector<Acc>(nb), std::vector<Acc>(nb)};  // [a < 0, a > 0]
  // Segments of kSegPx along the edge. A bright spot or scratch next to the edge (a distractor)
  // adds light to the feet it crosses, and the feet carry e (a spot on the dark side 175 px from
  // the corner: 0.37 px). Per half, each segment's profile in 1 px bins of d against the median of
  // its neighbours' (±3 segments, so the vignetting's slow change cancels): a segment whose mean
  // absolute deviation (each bin's × √count: segments cut short by the frame are not singled out
  // by their noise) lies beyond max(median + 8 robust σ, 3 × median) of the half's segments is
  // left out of every walk below, and so is its neighbour beyond 2 × median (a spot straddling
  // two segments: 0.12 -> 0.002 px). So are the segments past an outer corner (SegmentEnds).
  SegmentEnds ends(img, halfW);
  const int nSeg = ends.nSeg, nd = static_cast<int>(2 * halfW) + 1;
  std::array<std::vector<char>, 2> skip{std::vector<char>(nSeg, 0), std::vector<char>(nSeg, 0)};
  const auto segOf = [&](double a) { return ends.segment(a); };
  auto walk = [&](auto&& fn) {
    walkBand(img, in.x0, n, halfW, in.exclusion, [&](double d, double a, int I) {
      if (!skip[a > 0][segOf(a)]) fn(d, a, I);
    });
  };
  std::vector<double> segSum(2 * nSeg * nd, 0.0), segCnt(2 * nSeg * nd, 0.0);
  const auto accumulate = [&](bool segments) {
    walk([&](double d, double a, int I) {
      const int bi = static_cast<int>(std::floor((d + halfW) / kBinPx));
      if (bi < 0 || bi >= nb) return;
      Acc& b = acc[a > 0][bi];
      b.sd += d, b.si += I, b.count += 1, b.sat += I >= 255;
      if (!segments) return;
      const int k = ((a > 0) * nSeg + segOf(a)) * nd + std::min(nd - 1, static_cast<int>(d + halfW));
      segSum[k] += I, segCnt[k] += 1;
      ends.add(d, a, I);
    });
  };
  accumulate(true);
  bool anySkipped = false;
  {
    const auto present = ends.present();  // past an outer corner: no edge
    for (int h = 0; h < 2; ++h)
      for (int sg = 0; sg < nSeg; ++sg)
        if (!present[h][sg]) {
          skip[h][sg] = 1, anySkipped = true;
          for (int j = 0; j < nd; ++j) segCnt[(h * nSeg + sg) * nd + j] = 0;  // not a neighbour either
        }
  }
  for (int h = 0; h < 2; ++h) {
    std::vector<double> dev(nSeg, -1.0), devs, col;
    const auto meanAt = [&](int sg, int j) {
      const int k = (h * nSeg + sg) * nd + j;
      return segCnt[k] >= 4 ? segSum[k] / segCnt[k] : -1.0;
    };
    for (int sg = 0; sg < nSeg; ++sg) {
      double sum = 0, cnt = 0;
      for (int j = 0; j < nd; ++j) {
        const double m = meanAt(sg, j);
        if (m < 0) continue;
        col.clear();  // the neighbours' (±3 segments): the vignetting and the feet's slow drift cancel
        for (int o = std::max(0, sg - 3); o <= std::min(nSeg - 1, sg + 3); ++o)
          if (o != sg && meanAt(o, j) >= 0) col.push_back(meanAt(o, j));
        if (col.size() < 3) continue;
        std::nth_element(col.begin(), col.begin() + col.size() / 2, col.end());
        sum += std::abs(m - col[col.size() / 2]) * std::sqrt(segCnt[(h * nSeg + sg) * nd + j]), cnt += 1;
      }
      if (cnt >= nd / 2) dev[sg] = sum / cnt, devs.push_back(dev[sg]);
    }
    if (devs.size() < 5) continue;
    std::vector<double> sorted = devs;
    std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
    const double mDev = sorted[sorted.size() / 2];
    for (double& v : sorted) v = std::abs(v - mDev);
    std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
    const double cut = std::max(mDev + 8 * 1.4826 * sorted[sorted.size() / 2], 3 * mDev);
    std::vector<char> out(nSeg, 0);
    for (int sg = 0; sg < nSeg; ++sg) out[sg] = dev[sg] > cut;
    for (int sg = 0; sg < nSeg; ++sg)
      if (out[sg] || (dev[sg] > 2 * mDev && ((sg > 0 && out[sg - 1]) || (sg + 1 < nSeg && out[sg + 1]))))
        skip[h][sg] = 1, anySkipped = true;
  }
  if (anySkipped) {
    acc = {std::vector<Acc>(nb), std::vector<Acc>(nb)};
    accumulate(false);
  }
  // Per half: which side is lit, its dark level, and the linear (unclipped) bins.
  std::vector<EdgeBin> bins;
  std::array<int, 2> used{};
  std::array<double, 2> dFirst{}, dLast{};  // d of the first and last used bin per half
  std::array<int, 2> signOf{};
  std::array<double, 2> darkOf{};
  std::array<std::vector<double>, 2> footDen{std::vector<double>(nb, 0.0), std::vector<double>(nb, 0.0)};
  std::array<std::vector<int>, 2> binIdx{std::vector<int>(nb, -1), std::vector<int>(nb, -1)};
  for (int h = 0; h < 2; ++h) {
    double sumLo = 0, nLo = 0, sumHi = 0, nHi = 0;
    for (int i = 0; i < nb; ++i) {
      const Acc& b = acc[h][i];
      if (b.count == 0) continue;
      const double d = b.sd / b.count;
      if (d < -0.5 * halfW) sumLo += b.si, nLo += b.count;
      if (d > 0.5 * halfW) sumHi += b.si, nHi += b.count;
    }
    if (nLo < 20 || nHi < 20) continue;
    const int sign = sumHi / nHi > sumLo / nLo ? 1 : -1;
    const double dark = sign > 0 ? sumLo / nLo : sumHi / nHi;
    const double top = dark + 0.75 * (255 - dark);
    darkOf[h] = dark;
    signOf[h] = sign;
    // From the dark end towards the lit side, up to the first bin that clips or passes `top`
    // (the lit interior's stripe troughs would tie the fit to the stripes' weights).
    for (int q = 0; q < nb; ++q) {
      const int i = sign > 0 ? q : nb - 1 - q;
      const Acc& b = acc[h][i];
      if (b.count < 8) continue;
      const double y = b.si / b.count;
      if (b.sat > 0 || y > top) break;
      if (y > dark + 0.15 * (255 - dark)) footDen[h][i] = y - dark;
      binIdx[h][i] = static_cast<int>(bins.size());
      bins.push_back({b.sd / b.count, y, b.count, sign, i, {}});
      if (used[h] == 0) dFirst[h] = b.sd / b.count;
      dLast[h] = b.sd / b.count;
      ++used[h];
    }
  }
  if (signOf[0] * signOf[1] != -1) {
    out.why = "the stripe edge is not lit on opposite sides of the corner";
    return out;
  }
  // Each half's foot must span ≥ 2.5 px of d (12 quarter-pixel bins; an edge within a fraction of a
  // degree of a pixel axis fills only a few d phases: then fewer, sparser bins).
  if (used[0] < 6 || used[1] < 6 || std::abs(dLast[0] - dFirst[0]) < 2.5 || std::abs(dLast[1] - dFirst[1]) < 2.5) {
    out.why = "too few unclipped bins on one half of the stripe edge";
    return out;
  }
  // Row period along the edge from the foot: there the light is A(a)·X(d), A the rows' profile
  // (black matrix, period V in the image) and X the edge's, so (I − D)/(Ī(d) − D) − 1 is the rows'
  // modulation alone, unclipped. Its strongest harmonic within ± tolerance of the nominal gives
  // the LCD µm per image px (M⁻¹) and the stripe pitch H for the model.
  double pitch = in.periodPx;
  if (in.pitchVUm > 0 && in.umPerPxNominal > 0) {
    constexpr double kABin = 0.5;
    const double aMax = std::hypot(img.cols, img.rows) + 2;
    const int na = static_cast<int>(2 * aMax / kABin) + 1;
    std::vector<double> sr(na, 0.0), sc(na, 0.0);
    walk([&](double d, double a, int I) {
      const int bi = static_cast<int>(std::floor((d + halfW) / kBinPx));
      if (bi < 0 || bi >= nb) return;
      const int h = a > 0;
      if (!(footDen[h][bi] > 0)) return;
      // The profile at the pixel's own d (linear between bin means): within a 1/4 px bin the
      // foot's slope would otherwise leave a pixel-phase pattern, periodic along a with
      // 1/|sin φ| px near the pixel axes, right inside the row-period search range.
      const Acc& b = acc[h][bi];
      const double dc = b.sd / b.count;
      const int nbI = d > dc ? bi + 1 : bi - 1;
      double den = footDen[h][bi];
      if (nbI >= 0 && nbI < nb && acc[h][nbI].count >= 8 && acc[h][nbI].sat == 0) {
        const Acc& c = acc[h][nbI];
        const double dn = c.sd / c.count, yn = c.si / c.count - darkOf[h];
        if (std::abs(dn - dc) > 1e-6) den += (d - dc) / (dn - dc) * (yn - den);
      }
      if (!(den > 0)) return;
      const int ai = static_cast<int>((a + aMax) / kABin);
      sr[ai] += (I - darkOf[h]) / den - 1, sc[ai] += 1;
    });
    int aLo = na, aHi = -1;
    for (int i = 0; i < na; ++i)
      if (sc[i] > 0) aLo = std::min(aLo, i), aHi = std::max(aHi, i);
    if (aHi > aLo + 40) {
      // Hann-weighted Σ modulation per a-bin, bins aLo…aHi (uniform spacing: rotation recurrence).
      std::vector<double> v(aHi - aLo + 1);
      double wsum = 0;
      for (int i = aLo; i <= aHi; ++i) {
        const double w = std::pow(std::sin(std::numbers::pi * (i - aLo + 0.5) / (aHi - aLo + 1)), 2);
        v[i - aLo] = w * sr[i];
        wsum += w * sc[i];
      }
      const double a0 = (aLo + 0.5) * kABin - aMax;
      auto mag = [&](double f) {
        std::complex<double> z = 0, rot = std::polar(1.0, -2 * std::numbers::pi * f * a0);
        const std::complex<double> step = std::polar(1.0, -2 * std::numbers::pi * f * kABin);
        for (double x : v) z += x * rot, rot *= step;
        return std::abs(z);
      };
      const double f0 = in.umPerPxNominal / in.pitchVUm, span = in.pitchTolerance * f0;
      constexpr int kGrid = 40;  // 0.6 % of f₀ per step; the main lobe (±2/span) is ≥ 4 steps wide
      const double df = 2 * span / kGrid;
      int best = 0;
      double bestM = 0;
      for (int i = 0; i <= kGrid; ++i) {
        const double m = mag(f0 - span + i * df);
        if (m > bestM) bestM = m, best = i;
      }
      double f = f0 - span + best * df;
      if (best > 0 && best < kGrid) {
        for (double h : {df, 0.25 * df}) {
          const double m0 = mag(f - h), m1 = mag(f), m2 = mag(f + h);
          if (!(m0 > 0 && m1 > 0 && m2 > 0)) break;
          const double l0 = std::log(m0), l1 = std::log(m1), l2 = std::log(m2), den = l0 - 2 * l1 + l2;
          if (!(den < 0)) break;
          f += std::clamp(0.5 * h * (l0 - l2) / den, -h, h);
        }
        // A row modulation below 1 % (half-amplitude) is noise, not the black matrix (≈ 8 %).
        const double amp = 2 * mag(f) / std::max(wsum, 1.0);
        if (amp > 0.01) {
          out.umPerPx = f * in.pitchVUm;
          pitch = in.pitchHUm / out.umPerPx;
        }
      }
    }
  }
  const double fill = in.stripeFill;
  const Aperture ap{std::max(std::abs(n.x()), std::abs(n.y())), std::min(std::abs(n.x()), std::abs(n.y()))};
  // Row phase of each bin's pixels: the rows start at the corner (the row edge runs through x0),
  // period V/(µm per px) along the edge. The pixel aperture along the edge is the same trapezoid.
  const double umPx = out.umPerPx > 0 ? out.umPerPx : in.umPerPxNominal;
  const Eigen::Vector2d rows(in.pitchVUm > 0 && umPx > 0 && in.rowFill > 0 && in.rowFill < 1 ? in.pitchVUm / umPx : 0,
                             in.rowFill);
  if (rows[0] > 0)
    walk([&](double d, double a, int) {
      const int bi = static_cast<int>(std::floor((d + halfW) / kBinPx));
      if (bi < 0 || bi >= nb) return;
      const int k = binIdx[a > 0][bi];
      if (k < 0) return;
      double ph = std::abs(a) / rows[0];
      ph -= std::floor(ph);
      bins[k].phase[std::min(kRowPhases - 1, static_cast<int>(ph * kRowPhases))] += 1;
    });
  // Gauss–Newton (Levenberg damped) on (e, s) with the linear parameters projected out.
  double e = 0, s = std::clamp(in.sigmaPx, 0.3, in.maxSigmaPx);
  auto stripesFor = [&](double sv) { return static_cast<int>(std::ceil((halfW + 2 + 5 * sv) / (pitch / 3))) + 1; };
  // The profile averaged over 1 px in d (4 consecutive bins, the model likewise): structure at the
  // pixel pitch (a PSF applied on the pixel grid, near the pixel axes) averages out; a continuous
  // PSF loses nothing. An edge so close to a pixel axis that a half's pixels miss some quarter-pixel
  // phases (its d drifts by < 1 px along the half) has no full 1 px windows: its bins are fitted
  // as they are, against the model through the pixel aperture alone (exact for a continuous PSF).
  bool smoothed = true;
  {
    std::vector<EdgeBin> sm;
    for (std::size_t i = 0; i + 3 < bins.size(); ++i) {
      const EdgeBin& b0 = bins[i];
      const EdgeBin& b3 = bins[i + 3];
      if (b3.sign != b0.sign || std::abs(b3.index - b0.index) != 3) continue;
      EdgeBin m = b0;
      m.d = m.y = m.w = 0;
      m.phase = {};
      for (std::size_t k = i; k < i + 4; ++k) {
        m.d += 0.25 * bins[k].d, m.y += 0.25 * bins[k].y, m.w += 0.25 * bins[k].w;
        for (int q = 0; q < kRowPhases; ++q) m.phase[q] += bins[k].phase[q];
      }
      sm.push_back(m);
    }
    int nPlus = 0, nMinus = 0;
    for (const EdgeBin& b : sm) (b.sign > 0 ? nPlus : nMinus)++;
    if (nPlus >= 8 && nMinus >= 8)
      bins.swap(sm);
    else
      smoothed = false;
  }
  const Aperture apD{ap.cw, ap.sw, smoothed};
  // Start: the best of a few blurs (the texture's σ is unreliable on clipped frames); then the
  // flat dark tail beyond 4σ + 2 px of the edge only carries D: drop it (speed).
  {
    double best = std::numeric_limits<double>::infinity();
    Design D;
    for (double sv : {0.6, 1.1, 1.9}) {
      if (sv > in.maxSigmaPx + 0.5) break;
      design(bins, 0, sv, pitch, fill, stripesFor(sv), apD, rows, false, D);
      const double ssv = solveLinear(bins, D.c, nullptr, nullptr, nullptr);
      if (ssv < best) best = ssv, s = sv;
    }
    const double keep = 4 * s + 2;
    std::erase_if(bins, [&](const EdgeBin& b) { return b.sign * b.d < -keep; });
  }
  // Levenberg-damped Gauss-Newton on (e, s) from their current values; returns Σ w·r².
  // `lin` receives the linear parameters (D, α, β, γ) at the solution.
  // The Jacobian of the projected residuals by forward differences of 1e-4 in e and s, the
  // columns there taken to first order from their derivatives (the linear solve is redone).
  Eigen::Matrix2d info = Eigen::Matrix2d::Zero();  // JᵀJ of (e, s) at the last iteration of solve
  auto solve = [&](double& e, double& s, const Eigen::Vector3d* ratios, Eigen::Vector4d& lin) {
    Eigen::VectorXd r0, r1, r2;
    Design cur, trial;
    std::vector<Eigen::Vector4d> cols(bins.size());
    double lambda = 1e-3;
    design(bins, e, s, pitch, fill, stripesFor(s), apD, rows, true, cur);
    double ss = solveLinear(bins, cur.c, &r0, &lin, ratios);
    for (int it = 0; it < 12; ++it) {
      const double he = 1e-4, hs = 1e-4;
      for (std::size_t i = 0; i < bins.size(); ++i) cols[i] = cur.c[i] + he * cur.ce[i];
      solveLinear(bins, cols, &r1, nullptr, ratios);
      for (std::size_t i = 0; i < bins.size(); ++i) cols[i] = cur.c[i] + hs * cur.cs[i];
      solveLinear(bins, cols, &r2, nullptr, ratios);
      Eigen::MatrixXd J(r0.size(), 2);
      J.col(0) = (r1 - r0) / he;
      J.col(1) = (r2 - r0) / hs;
      Eigen::Matrix2d A = J.transpose() * J;
      info = A;
      const Eigen::Vector2d g = J.transpose() * r0;
      bool improved = false;
      Eigen::Vector2d step = Eigen::Vector2d::Zero();
      for (int tries = 0; tries < 8 && !improved; ++tries) {
        Eigen::Matrix2d Ad = A;
        Ad.diagonal() *= 1 + lambda;
        step = -Ad.ldlt().solve(g);
        step[0] = std::clamp(step[0], -0.5, 0.5);
        step[1] = std::clamp(step[1], -0.5 * s, 0.5 * s);
        const double sn = std::max(0.1, s + step[1]);
        Eigen::VectorXd rn;
        Eigen::Vector4d linTry;
        design(bins, e + step[0], sn, pitch, fill, stripesFor(sn), apD, rows, true, trial);
        const double ssn = solveLinear(bins, trial.c, &rn, &linTry, ratios);
        if (ssn <= ss) {
          e += step[0], s = sn, ss = ssn, r0 = rn, lin = linTry;
          std::swap(cur, trial);
          lambda = std::max(1e-6, lambda * 0.3);
          improved = true;
        } else {
          lambda *= 10;
        }
      }
      if (!improved || (std::abs(step[0]) < 1e-3 && std::abs(step[1]) < 1e-3)) break;  // px: < 1/10 of the noise
    }
    return ss;
  };
  Eigen::Vector4d lin;
  double ss = solve(e, s, nullptr, lin);
  // With the weights free, the feet of a strongly clipped edge trade its position against the
  // first stripes' weights (own renders: σ 0.016–0.021 px along LCD X; with the true weights
  // 0.004). When the feet show less than 40 % of the rise (the free fit's stripe amplitude
  // against the 75 % cut), refit with the weights the row edge's feet show, their stripe phase
  // taken from the edge the free fit found. Those weights average the mura of many stripes, not
  // the two next to e, hence the gate: a feet-rich fit does better with its own. Own held-out-
  // style sets (seeds 21, 22; held-out 9001, 555 checkers; gates 0.3–0.5 all gain):
  // 0.0180/0.0192/0.0245/0.0180 → 0.0163/0.0151/0.0216/0.0158 px RMS.
  const double riseSeen = 0.75 * (255 - lin[0]) / std::max(1e-9, lin.tail<3>().mean());
  if (riseSeen < 0.4) {
    // Accepted only at a fixed point: the weights measured about the refitted edge must match
    // those the refit used (a wrong stripe phase or a feet-poor row edge moves both).
    const auto w = stripeWeightsFromRowFeet(img, in, e, pitch, s);
    double e2 = e, s2 = s;
    Eigen::Vector4d lin2;
    const double ss2 = w ? solve(e2, s2, &*w, lin2) : 0;
    const auto wCheck = w && std::abs(e2 - e) < 0.5 && s2 < in.maxSigmaPx + 0.5
                            ? stripeWeightsFromRowFeet(img, in, e2, pitch, s2)
                            : std::nullopt;
    if (wCheck && (*wCheck - *w).cwiseAbs().maxCoeff() < 0.03) {
      e = e2, s = s2, ss = ss2, lin = lin2;
      out.weightsMeasured = true;
      out.stripeWeights = *w;
    }
  }
  double wsum = 0;
  for (const EdgeBin& b : bins) wsum += b.w;
  out.rmsDn = std::sqrt(ss / wsum);
  out.bins = static_cast<int>(bins.size());
  out.sigmaPx = s;
  out.offsetPx = e;
  // σ of e: the Gauss–Newton covariance σ̂²·(JᵀJ)⁻¹_ee, σ̂² = Σw·r²/(bins − 6) (e, s, D, α, β, γ);
  // the 1 px running mean makes 4 neighbouring bins share their noise, so the bins hold ~¼ of the
  // independent data the unit-weight count assumes: × 4 when smoothed.
  const double dof = static_cast<double>(bins.size()) - 6;
  if (dof > 0 && std::abs(info.determinant()) > 0) {
    const double v = (smoothed ? 4.0 : 1.0) * ss / dof * info.inverse()(0, 0);
    out.offsetSigmaPx = v > 0 && std::isfinite(v) ? std::sqrt(v) : 0;
  }
  // The halves' bloom difference stays well below 1 px (σ ≤ 3 px, stripe weights within 2×).
  if (!(std::abs(e) < 1) || !(s < in.maxSigmaPx + 0.5) || !(lin[1] > 0) || !(lin[3] > 0)) {
    out.why = "clipped stripe edge fit out of range";
    return out;
  }
  out.ok = true;
  return out;
}

}  // namespace mtp::detail
