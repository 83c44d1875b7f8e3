#include "MatchedBandProfile.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mtp::detail {
namespace {

// Grid position (in nodes) → fixed point with 16 fraction bits, rounded to nearest. Over a run of
// n pixels the step's rounding adds ≤ n/131072 node, < 1e-4 px.
std::int32_t fixedPos(double nodes) {
  const double x = nodes * 65536.0;
  return static_cast<std::int32_t>(x < 0 ? x - 0.5 : x + 0.5);
}

}  // namespace

bool MatchedBandProfile::binPoints(const cv::Mat& img, double background, double readVar, double shotDnPerDn,
                                   const Eigen::Vector2d& o, const BandLine& L, double binLen,
                                   std::vector<BinPoint>& out, int profileStep, double periodPx) {
  out.clear();
  // Fixed-point positions (16 fraction bits in an int32) hold grids of up to 2¹⁴ nodes: bands
  // wider than ±1000 px (never a line of a valid setup) are left to the centroid.
  if (!(L.h > 0 && L.h <= 1000)) return false;
  constexpr double q = 0.125, invQ = 1.0 / q;
  // Grid nodes k = 0..nT−1 at d = (k − K)·q; |d| ≤ h maps to [2, nT − 3], so node i + 1 exists.
  const int K = static_cast<int>(std::ceil(L.h * invQ)) + 2;
  const int nT = 2 * K + 1;
  // Tent splat in fixed point: position in units of q/65536, weights f/256 (the node fraction to
  // 1/2048 px); S in DN/256, N in counts/256 (int64: no overflow for any band of a 50 Mpx frame).
  // Along-line phase φ = a/P mod 1 as a uint32 (2³² = one LCD period P): bin φ·kPhaseBins.
  const bool byRows = std::abs(L.n.x()) >= std::abs(L.n.y());
  const double da = byRows ? L.t.x() : L.t.y();
  const bool phased = periodPx > 1.0 && std::isfinite(periodPx);
  const double invP = phased ? 1.0 / periodPx : 0.0;
  constexpr double kTurn = 4294967296.0;
  const auto phaseOf = [&](double a) {
    const double x = a * invP;
    const double fr = x - std::floor(x);
    return static_cast<std::uint32_t>(std::min(fr * kTurn, kTurn - 1));
  };
  const std::uint32_t dph = static_cast<std::uint32_t>(static_cast<std::int64_t>(std::llround(da * invP * kTurn)));
  constexpr int kShift = 32 - kPhaseBinsLog2;
  // Tent splat in d × nearest phase bin: S (DN/256) and N (counts/256) per (node, phase).
  sI_.assign(static_cast<std::size_t>(nT) * kPhaseBins, 0);
  nI_.assign(static_cast<std::size_t>(nT) * kPhaseBins, 0);
  std::int64_t* S = sI_.data();
  std::int64_t* N = nI_.data();
  forEachBandRun(
      img, o, L,
      [&](const std::uint8_t* px, std::ptrdiff_t stride, int n, double d0, double dd, double a, bool, int) {
        std::int32_t pos = fixedPos(d0 * invQ + K);
        const std::int32_t dpos = fixedPos(dd * invQ);
        std::uint32_t ph = phaseOf(a - 0.5 * (n - 1) * da);
        for (int r = 0; r < n; ++r, pos += dpos, px += stride, ph += dph) {
          const int i = ((pos >> 16) << kPhaseBinsLog2) + static_cast<int>(ph >> kShift);
          const std::int64_t f = (pos >> 8) & 255, v = *px, fv = f * v;
          S[i] += (v << 8) - fv;
          S[i + kPhaseBins] += fv;
          N[i] += 256 - f;
          N[i + kPhaseBins] += f;
        }
      },
      profileStep);
  // Along-line brightness g(φ): the band's mean intensity above the background in each phase bin,
  // relative to the whole band's (the band spans the cross profile at every phase, so the mean
  // is g(φ)·∫μ/2h). 1 everywhere without a period.
  double gs[kPhaseBins], gn[kPhaseBins];
  for (int j = 0; j < kPhaseBins; ++j) gs[j] = gn[j] = 0;
  s_.assign(nT, 0.0);
  n_.assign(nT, 0.0);
  for (int k = 0; k < nT; ++k)
    for (int j = 0; j < kPhaseBins; ++j) {
      const double sv = static_cast<double>(S[k * kPhaseBins + j]) * (1.0 / 256);
      const double nv = static_cast<double>(N[k * kPhaseBins + j]) * (1.0 / 256);
      s_[k] += sv;
      n_[k] += nv;
      gs[j] += sv - background * nv;
      gn[j] += nv;
    }
  double gAll = 0, nAll = 0;
  for (int j = 0; j < kPhaseBins; ++j) { gAll += gs[j]; nAll += gn[j]; }
  for (int j = 0; j < kPhaseBins; ++j)
    gain_[j] = phased && gAll > 0 && gn[j] > 0 && gs[j] > 0 ? (gs[j] / gn[j]) / (gAll / nAll) : 1.0;
  // G(d) = Σ g(φ)·tent: the profile μ(d) = Σ(I − bg)·tent / G is the line's cross profile at
  // unit along-line brightness, whichever phases the pixels near d happen to sample.
  g_.assign(nT, 0.0);
  for (int k = 0; k < nT; ++k)
    for (int j = 0; j < kPhaseBins; ++j)
      g_[k] += gain_[j] * static_cast<double>(N[k * kPhaseBins + j]) * (1.0 / 256);
  // Coverage: every grid node inside |d| ≤ h − 0.5 must have support from both sides' pixels.
  const int inner = static_cast<int>(std::floor((L.h - 0.5) * invQ));
  const double minSupport = 2.0 / std::max(1, profileStep);
  for (int k = K - inner; k <= K + inner; ++k)
    if (n_[k] < minSupport) return false;
  // Symmetrised mean profile above the background; nodes without support on either side: none.
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  mu_.assign(nT, nan);
  for (int k = 0; k < nT; ++k) {
    const int r = nT - 1 - k;
    if (n_[k] < 0.5 * minSupport || n_[r] < 0.5 * minSupport) continue;
    const double gw = g_[k] + g_[r];
    if (!(gw > 0)) continue;
    mu_[k] = (s_[k] + s_[r] - background * (n_[k] + n_[r])) / gw;
  }
  // Light smoothing ([1 2 1]/4) against the profile's own noise (s_ reused), then μ' by central
  // differences; u = μ'/v and P = μ'²/v at the nodes, zero where μ is unknown or clipped (within
  // 5 DN of 255).
  for (int k = 0; k < nT; ++k) {
    const bool edge = k == 0 || k == nT - 1 || !std::isfinite(mu_[k - 1]) || !std::isfinite(mu_[k + 1]);
    s_[k] = edge ? mu_[k] : 0.25 * (mu_[k - 1] + 2 * mu_[k] + mu_[k + 1]);
  }
  mu_.swap(s_);
  u_.assign(nT, 0.0);
  p_.assign(nT, 0.0);
  for (int k = 1; k + 1 < nT; ++k) {
    if (!std::isfinite(mu_[k - 1]) || !std::isfinite(mu_[k + 1]) || !std::isfinite(mu_[k])) continue;
    if (mu_[k] + background > 250) continue;
    const double der = (mu_[k + 1] - mu_[k - 1]) * (0.5 * invQ);
    const double var = readVar + shotDnPerDn * std::max(0.0, mu_[k]);
    u_[k] = der / var;
    p_[k] = der * der / var;
  }
  for (int k = 0; k < nT; ++k)
    if (!std::isfinite(mu_[k])) mu_[k] = 0;
  // Interpolation table (one 32-byte entry per node): μ here includes the background.
  nodes_.assign(nT, Node{});
  for (int k = 0; k + 1 < nT; ++k) {
    Node& t = nodes_[k];
    t.mu = static_cast<float>(mu_[k]);
    t.dmu = static_cast<float>(mu_[k + 1] - mu_[k]);
    t.u = static_cast<float>(u_[k]);
    t.du = static_cast<float>(u_[k + 1] - u_[k]);
    t.p = static_cast<float>(p_[k]);
    t.dp = static_cast<float>(p_[k + 1] - p_[k]);
  }
  // g between phase-bin centres (tent), indexed by φ − half a bin.
  for (int j = 0; j < kPhaseBins; ++j) {
    gainT_[j].g = static_cast<float>(gain_[j]);
    gainT_[j].dg = static_cast<float>(gain_[(j + 1) % kPhaseBins] - gain_[j]);
  }
  const int off = static_cast<int>((img.cols + img.rows) / binLen) + 2;
  bins_.assign(2 * off + 1, BinSums{});
  const double invBin = 1.0 / binLen;
  const Node* T = nodes_.data();
  forEachBandRun(img, o, L, [&](const std::uint8_t* px, std::ptrdiff_t stride, int n, double d0, double dd, double a,
                                bool clipped, int) {
    const int b = floorToInt(a * invBin) + off;
    if (b < 0 || b >= static_cast<int>(bins_.size())) return;
    // Fixed-point grid position as in the splat; the fraction interpolates the table. Pixel
    // model bg + g(φ)·μ(d − s): residual (I − bg − g·μ), weight g·u, information g²·P.
    std::int32_t pos = fixedPos(d0 * invQ + K);
    const std::int32_t dpos = fixedPos(dd * invQ);
    std::uint32_t ph = phaseOf(a - 0.5 * (n - 1) * da) - (1u << (kShift - 1));
    constexpr float kFrac = 1.0f / 65536;
    const float bgf = static_cast<float>(background);
    const GainNode* GT = gainT_;
    // Two partial sums each (even / odd pixels) so the adds do not wait on each other.
    float num0 = 0, num1 = 0, den0 = 0, den1 = 0;
    int r = 0;
    auto term = [&](float& num, float& den) {
      const Node& t = T[pos >> 16];
      const GainNode& gt = GT[ph >> kShift];
      const float f = static_cast<float>(pos & 0xFFFF) * kFrac, v = static_cast<float>(*px) - bgf;
      const float g = gt.g + static_cast<float>((ph >> (kShift - 16)) & 0xFFFF) * kFrac * gt.dg;
      const float gu = g * (t.u + f * t.du);
      num += (v - g * (t.mu + f * t.dmu)) * gu;
      den += g * g * (t.p + f * t.dp);
      pos += dpos;
      px += stride;
      ph += dph;
    };
    for (; r + 1 < n; r += 2) {
      term(num0, den0);
      term(num1, den1);
    }
    if (r < n) term(num0, den0);
    BinSums& B = bins_[b];
    const double den = static_cast<double>(den0) + den1;
    B.num += static_cast<double>(num0) + num1;
    B.den += den;
    B.pa += den * a;
    B.count += n;
    B.clipped |= clipped;
  });
  std::vector<double> dens;
  dens.reserve(bins_.size());
  const double expect = 2 * L.h * binLen;
  for (const BinSums& B : bins_)
    if (!B.clipped && B.count >= 0.6 * expect && B.den > 0) dens.push_back(B.den);
  if (dens.empty()) return true;
  std::nth_element(dens.begin(), dens.begin() + dens.size() / 2, dens.end());
  const double med = dens[dens.size() / 2];
  for (const BinSums& B : bins_) {
    if (B.clipped || B.count < 0.6 * expect || !(B.den > 0.25 * med)) continue;
    out.push_back({B.pa / B.den, -B.num / B.den, B.den});
  }
  return true;
}

}  // namespace mtp::detail
