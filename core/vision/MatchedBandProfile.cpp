#include "MatchedBandProfile.h"

#include "StandardNormal.h"

#include <algorithm>
#include <cmath>
#include <limits>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace mtp::detail {
namespace {

// Level (DN) below which a pixel is taken as unclipped: 255 less a few σ of read noise.
constexpr double kUnclippedDn = 240;
// Pixel level (DN) from which a pixel reads as clipped (parametric mode): the top of the 8-bit range.
constexpr double kCensoredDn = 254.5;

// Grid position (in nodes) → fixed point with 16 fraction bits, rounded to nearest. Over a run of
// n pixels the step's rounding adds ≤ n/131072 node, < 1e-4 px.
std::int32_t fixedPos(double nodes) {
  const double x = nodes * 65536.0;
  return static_cast<std::int32_t>(x < 0 ? x - 0.5 : x + 0.5);
}

// The profile's image-line step: the largest k ≤ maxStep whose every k-th line still sees the
// sub-pixel phases that all lines see. `shift` is the band's phase advance per image line in
// pixels (the line's slope against the walk); a slope near p/q with q | k puts every k-th line at
// one phase (1:2 and k = 2, 4: the profile then has ripples at the pixel lattice, which the bins
// lock to, 0.1–0.2 px). Measure: the widest gap between the phases of 16 consecutive sampled lines.
int phaseDiverseStep(double shift, int maxStep) {
  const auto widestGap = [&](int k) {
    double ph[16];
    for (int j = 0; j < 16; ++j) {
      const double x = j * k * shift;
      ph[j] = x - floorToInt(x);
    }
    std::sort(ph, ph + 16);
    double gap = 1 - ph[15] + ph[0];
    for (int j = 1; j < 16; ++j) gap = std::max(gap, ph[j] - ph[j - 1]);
    return gap;
  };
  const double limit = std::max(0.25, 1.5 * widestGap(1));
  for (int k = maxStep; k > 1; --k)
    if (widestGap(k) <= limit) return k;
  return 1;
}

}  // namespace

bool MatchedBandProfile::binPoints(const cv::Mat& img, double background, double readVar, double shotDnPerDn,
                                   const Eigen::Vector2d& o, const BandLine& L, double binLen,
                                   std::vector<BinPoint>& out, int profileStep, double periodPx,
                                   const LineShape* shape) {
  out.clear();
  // Fixed-point positions (16 fraction bits in an int32) hold grids of up to 2¹⁴ nodes: bands
  // wider than ±1000 px (never a line of a valid setup) are left to the centroid.
  if (!(L.h > 0 && L.h <= 1000)) return false;
  if (shape && !(shape->widthPx >= 0 && shape->sigmaPx > 0 && std::isfinite(shape->widthPx + shape->sigmaPx)))
    return false;
  constexpr double q = 0.125, invQ = 1.0 / q;
  // Grid nodes k = 0..nT−1 at d = (k − K)·q; |d| ≤ h maps to [2, nT − 3], so node i + 1 exists.
  const int K = static_cast<int>(std::ceil(L.h * invQ)) + 2;
  const int nT = 2 * K + 1;
  // Tent splat in fixed point: position in units of q/65536, weights f/256 (the node fraction to
  // 1/2048 px); S in DN/256, N in counts/256 (int64: no overflow for any band of a 50 Mpx frame).
  // Along-line phase φ = a/P mod 1 as a uint32 (2³² = one LCD period P): bin φ·kPhaseBins.
  const bool byRows = std::abs(L.n.x()) >= std::abs(L.n.y());
  const double da = byRows ? L.t.x() : L.t.y();
  profileStep = phaseDiverseStep(std::abs(byRows ? L.n.y() / L.n.x() : L.n.x() / L.n.y()), std::max(1, profileStep));
  const bool phased = periodPx > 1.0 && std::isfinite(periodPx);
  const double invP = phased ? 1.0 / periodPx : 0.0;
  constexpr double kTurn = 4294967296.0;
  const auto phaseOf = [&](double a) {
    const double x = a * invP;
    const double fr = x - floorToInt(x);
    return static_cast<std::uint32_t>(std::min(fr * kTurn, kTurn - 1));
  };
  const std::uint32_t dph = static_cast<std::uint32_t>(static_cast<std::int64_t>(std::llround(da * invP * kTurn)));
  constexpr int kShift = 32 - kPhaseBinsLog2;
  // Tent splat in d × nearest phase bin: S (DN/256) and N (counts/256) per (node, phase).
  sI_.assign(static_cast<std::size_t>(nT) * kPhaseBins, 0);
  nI_.assign(static_cast<std::size_t>(nT) * kPhaseBins, 0);
  std::int64_t* S = sI_.data();
  std::int64_t* N = nI_.data();
  // ∫μ for the parametric mode: per run Σ(I − bg)·|Δd| (a full run sums the unit-spaced samples of μ).
  double areaSum = 0;
  int areaRuns = 0;
  const int fullRun = static_cast<int>(std::floor(2 * L.h / std::max(std::abs(byRows ? L.n.x() : L.n.y()), 1e-9)));
  forEachBandRun(
      img, o, L,
      [&](const std::uint8_t* px, std::ptrdiff_t stride, int n, double d0, double dd, double a, bool, int) {
        if (n >= fullRun) {
          std::int64_t sv = 0;
          for (int r = 0; r < n; ++r) sv += px[r * stride];
          areaSum += (static_cast<double>(sv) - background * n) * std::abs(dd);
          ++areaRuns;
        }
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
  for (int j = 0; j < kPhaseBins; ++j) {
    gAll += gs[j];
    nAll += gn[j];
  }
  for (int j = 0; j < kPhaseBins; ++j)
    gain_[j] = phased && gAll > 0 && gn[j] > 0 && gs[j] > 0 ? (gs[j] / gn[j]) / (gAll / nAll) : 1.0;
  // Coverage: every grid node inside |d| ≤ h − 0.5 must have support from both sides' pixels.
  const int inner = static_cast<int>(std::floor((L.h - 0.5) * invQ));
  const double minSupport = 2.0 / std::max(1, profileStep);
  if (!shape)
    for (int k = K - inner; k <= K + inner; ++k)
      if (n_[k] < minSupport) return false;
  // G(d) = Σ g(φ)·tent: the profile μ(d) = Σ(I − bg)·tent / G is the line's cross profile at
  // unit along-line brightness, whichever phases the pixels near d happen to sample; symmetrised
  // (nodes without support on either side: none).
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  const auto symmetrisedProfile = [&]() {
    g_.assign(nT, 0.0);
    for (int k = 0; k < nT; ++k)
      for (int j = 0; j < kPhaseBins; ++j) g_[k] += gain_[j] * static_cast<double>(N[k * kPhaseBins + j]) * (1.0 / 256);
    mu_.assign(nT, nan);
    for (int k = 0; k < nT; ++k) {
      const int r = nT - 1 - k;
      if (n_[k] < 0.5 * minSupport || n_[r] < 0.5 * minSupport) continue;
      const double gw = g_[k] + g_[r];
      if (!(gw > 0)) continue;
      mu_[k] = (s_[k] + s_[r] - background * (n_[k] + n_[r])) / gw;
    }
  };
  // Parametric mode: μ and μ' (dmu_) at the nodes from the shape, A = ∫μ / w.
  const auto parametricProfile = [&]() {
    const double area = areaRuns > 0 ? areaSum / areaRuns : 0.0;
    const double w = shape->widthPx, sg = shape->sigmaPx, hw = 0.5 * w, inv = 1.0 / sg;
    // ∫ of the shape at unit height is w (w → 0: a Gaussian of unit area, A = area).
    const double amp = area / std::max(w, 1e-6);
    mu_.assign(nT, 0.0);
    dmu_.assign(nT, 0.0);
    for (int k = 0; k < nT; ++k) {
      const double d = (k - K) * q;
      double c0, p0, c1, p1;
      StandardNormal::eval((d + hw) * inv, c0, p0);
      StandardNormal::eval((d - hw) * inv, c1, p1);
      if (w > 1e-6) {
        mu_[k] = amp * (c0 - c1);
        dmu_[k] = amp * (p0 - p1) * inv;
      } else {
        mu_[k] = area * p0 * inv;
        dmu_[k] = -area * p0 * inv * d * inv * inv;
      }
    }
  };
  if (shape)
    parametricProfile();
  else
    symmetrisedProfile();
  // g again, now against the profile on the nodes well below saturation only: g_j = Σ_k (S_kj −
  // bg·N_kj) / Σ_k μ_k·N_kj. The band mean above leaves the profile's shape in g wherever the phase
  // bins sample d unevenly, and a clipped core (flat at 255 whatever the phase) flattens it: there
  // the edges, which carry the position, would be fitted with the wrong brightness.
  if (phased) {
    double num[kPhaseBins] = {}, den[kPhaseBins] = {}, all = 0, cnt = 0;
    for (int k = 0; k < nT; ++k) {
      if (!std::isfinite(mu_[k]) || !(mu_[k] > 0) || mu_[k] + background > kUnclippedDn) continue;
      for (int j = 0; j < kPhaseBins; ++j) {
        const double sv = static_cast<double>(S[k * kPhaseBins + j]) * (1.0 / 256);
        const double nv = static_cast<double>(N[k * kPhaseBins + j]) * (1.0 / 256);
        num[j] += sv - background * nv;
        den[j] += mu_[k] * nv;
      }
    }
    bool ok = true;
    for (int j = 0; j < kPhaseBins; ++j) ok = ok && den[j] > 0 && num[j] > 0;
    if (ok) {
      for (int j = 0; j < kPhaseBins; ++j) {
        gain_[j] = num[j] / den[j];
        all += gain_[j] * gn[j];
        cnt += gn[j];
      }
      for (int j = 0; j < kPhaseBins; ++j) gain_[j] *= cnt / all;  // pixel-weighted mean 1
      if (!shape) symmetrisedProfile();
    }
  }
  // Light smoothing ([1 2 1]/4) against the profile's own noise (s_ reused), then μ' by central
  // differences; u = μ'/v and P = μ'²/v at the nodes, zero where μ is unknown or clipped (within
  // 5 DN of 255).
  if (!shape) {
    for (int k = 0; k < nT; ++k) {
      const bool edge = k == 0 || k == nT - 1 || !std::isfinite(mu_[k - 1]) || !std::isfinite(mu_[k + 1]);
      s_[k] = edge ? mu_[k] : 0.25 * (mu_[k - 1] + 2 * mu_[k] + mu_[k + 1]);
    }
    mu_.swap(s_);
  }
  u_.assign(nT, 0.0);
  p_.assign(nT, 0.0);
  m_.assign(nT, 0.0);
  for (int k = 1; k + 1 < nT; ++k) {
    if (!std::isfinite(mu_[k - 1]) || !std::isfinite(mu_[k + 1]) || !std::isfinite(mu_[k])) continue;
    if (!shape && mu_[k] + background > kUnclippedDn) continue;
    const double der = shape ? dmu_[k] : (mu_[k + 1] - mu_[k - 1]) * (0.5 * invQ);
    const double var = readVar + shotDnPerDn * std::max(0.0, mu_[k]);
    u_[k] = der / var;
    p_[k] = der * der / var;
    m_[k] = mu_[k] / var;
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
    t.m = static_cast<float>(m_[k]);
    t.dm = static_cast<float>(m_[k + 1] - m_[k]);
  }
  // g between phase-bin centres (tent), indexed by φ − half a bin.
  for (int j = 0; j < kPhaseBins; ++j) {
    gainT_[j].g = static_cast<float>(gain_[j]);
    gainT_[j].dg = static_cast<float>(gain_[(j + 1) % kPhaseBins] - gain_[j]);
  }
  const int off = static_cast<int>((img.cols + img.rows) / binLen) + 2;
  bins_.assign(2 * off + 1, BinSums{});
  const double invBin = 1.0 / binLen;
  static_assert(sizeof(Node) == 32 && sizeof(GainNode) == 8, "the evaluation reads table entries as packed floats");
  const Node* T = nodes_.data();
  forEachBandRun(
      img, o, L,
      [&](const std::uint8_t* px, std::ptrdiff_t stride, int n, double d0, double dd, double a, bool clipped, int) {
        const int b = floorToInt(a * invBin) + off;
        if (b < 0 || b >= static_cast<int>(bins_.size())) return;
        // Fixed-point grid position as in the splat; the fraction interpolates the table. Pixel
        // model bg + (1 + α)·g(φ)·μ(d − s), linearised at α = s = 0: residual e = I − bg − g·μ on the
        // columns g·μ (α) and −g·μ' (s), weights 1/v. Per pixel the five sums of the bin's 2×2 normal
        // equations: e·g·μ/v, e·g·u, g²·μ²/v, g²·μ·u, g²·P (u = μ'/v, P = μ'²/v).
        std::int32_t pos = fixedPos(d0 * invQ + K);
        const std::int32_t dpos = fixedPos(dd * invQ);
        std::uint32_t ph = phaseOf(a - 0.5 * (n - 1) * da) - (1u << (kShift - 1));
        constexpr float kFrac = 1.0f / 65536;
        // Measured μ: it includes the clipping, and pixels it puts near 255 get no weight (clipAt).
        // Parametric mode: the shape's amplitude comes from the clipped band, so the model cannot
        // tell which pixels clipped: a pixel at the top of the range is censored instead.
        const float bgf = static_cast<float>(background),
                    clipAt = static_cast<float>(shape ? 1e9 : kUnclippedDn - background);
        const float censorAt = static_cast<float>((shape ? kCensoredDn : 256.0) - background);
        const GainNode* GT = gainT_;
        Sums5 s0, s1;
#if defined(__SSE2__)
        // Four pixels per step (x86-64 baseline): the lanes' table entries are loaded and transposed
        // to μ, μ', u, … vectors; lanes past the run's end get no weight (and lane 0's entry).
        __m128 ea = _mm_setzero_ps(), es = ea, aa = ea, as = ea, ssv = ea;
        const __m128i lane = _mm_set_epi32(3, 2, 1, 0), lo16 = _mm_set1_epi32(0xFFFF);
        const __m128 fracV = _mm_set1_ps(kFrac), bgV = _mm_set1_ps(bgf), clipV = _mm_set1_ps(clipAt),
                     censorV = _mm_set1_ps(censorAt);
        __m128i vpos = _mm_add_epi32(_mm_set1_epi32(pos), _mm_set_epi32(3 * dpos, 2 * dpos, dpos, 0));
        __m128i vph = _mm_add_epi32(
            _mm_set1_epi32(static_cast<int>(ph)),
            _mm_set_epi32(static_cast<int>(3 * dph), static_cast<int>(2 * dph), static_cast<int>(dph), 0));
        const __m128i step4pos = _mm_set1_epi32(4 * dpos), step4ph = _mm_set1_epi32(static_cast<int>(4 * dph));
        const float* TF = reinterpret_cast<const float*>(T);
        const float* GF = reinterpret_cast<const float*>(GT);
        for (int r0 = 0; r0 < n; r0 += 4) {
          const int rem = std::min(4, n - r0);
          alignas(16) std::int32_t node[4], pbin[4];
          _mm_store_si128(reinterpret_cast<__m128i*>(node), _mm_srai_epi32(vpos, 16));
          _mm_store_si128(reinterpret_cast<__m128i*>(pbin), _mm_srli_epi32(vph, kShift));
          for (int k = rem; k < 4; ++k) node[k] = node[0];
          __m128 mu = _mm_loadu_ps(TF + 8 * node[0]), dmu = _mm_loadu_ps(TF + 8 * node[1]),
                 u = _mm_loadu_ps(TF + 8 * node[2]), du = _mm_loadu_ps(TF + 8 * node[3]);
          __m128 p = _mm_loadu_ps(TF + 8 * node[0] + 4), dp = _mm_loadu_ps(TF + 8 * node[1] + 4),
                 m = _mm_loadu_ps(TF + 8 * node[2] + 4), dm = _mm_loadu_ps(TF + 8 * node[3] + 4);
          _MM_TRANSPOSE4_PS(mu, dmu, u, du);
          _MM_TRANSPOSE4_PS(p, dp, m, dm);
          const __m128 g01 =
              _mm_unpacklo_ps(_mm_loadl_pi(_mm_setzero_ps(), reinterpret_cast<const __m64*>(GF + 2 * pbin[0])),
                              _mm_loadl_pi(_mm_setzero_ps(), reinterpret_cast<const __m64*>(GF + 2 * pbin[1])));
          const __m128 g23 =
              _mm_unpacklo_ps(_mm_loadl_pi(_mm_setzero_ps(), reinterpret_cast<const __m64*>(GF + 2 * pbin[2])),
                              _mm_loadl_pi(_mm_setzero_ps(), reinterpret_cast<const __m64*>(GF + 2 * pbin[3])));
          const __m128 gv = _mm_movelh_ps(g01, g23), dg = _mm_movehl_ps(g23, g01);
          const __m128 f = _mm_mul_ps(_mm_cvtepi32_ps(_mm_and_si128(vpos, lo16)), fracV);
          const __m128 pf = _mm_mul_ps(_mm_cvtepi32_ps(_mm_and_si128(_mm_srli_epi32(vph, kShift - 16), lo16)), fracV);
          const std::uint8_t* q = px + r0 * stride;
          const __m128 v = _mm_sub_ps(
              _mm_set_ps(rem > 3 ? q[3 * stride] : 0, rem > 2 ? q[2 * stride] : 0, rem > 1 ? q[stride] : 0, q[0]), bgV);
          const __m128 g = _mm_add_ps(gv, _mm_mul_ps(pf, dg));
          const __m128 pred = _mm_mul_ps(g, _mm_add_ps(mu, _mm_mul_ps(f, dmu)));
          const __m128 valid = _mm_and_ps(_mm_and_ps(_mm_cmplt_ps(pred, clipV), _mm_cmplt_ps(v, censorV)),
                                          _mm_castsi128_ps(_mm_cmplt_epi32(lane, _mm_set1_epi32(rem))));
          const __m128 keep = _mm_and_ps(valid, g);
          const __m128 uu = _mm_mul_ps(keep, _mm_add_ps(u, _mm_mul_ps(f, du)));
          const __m128 mm = _mm_mul_ps(keep, _mm_add_ps(m, _mm_mul_ps(f, dm)));
          const __m128 e = _mm_sub_ps(v, pred);
          ea = _mm_add_ps(ea, _mm_mul_ps(e, mm));
          es = _mm_add_ps(es, _mm_mul_ps(e, uu));
          aa = _mm_add_ps(aa, _mm_mul_ps(pred, mm));
          as = _mm_add_ps(as, _mm_mul_ps(pred, uu));
          ssv = _mm_add_ps(ssv, _mm_mul_ps(_mm_mul_ps(keep, g), _mm_add_ps(p, _mm_mul_ps(f, dp))));
          vpos = _mm_add_epi32(vpos, step4pos);
          vph = _mm_add_epi32(vph, step4ph);
        }
        const auto hsum = [](__m128 x) {
          x = _mm_add_ps(x, _mm_movehl_ps(x, x));
          return _mm_cvtss_f32(_mm_add_ss(x, _mm_shuffle_ps(x, x, 1)));
        };
        s0 = Sums5{hsum(ea), hsum(es), hsum(aa), hsum(as), hsum(ssv)};
#else
        // Two partial sums each (even / odd pixels) so the adds do not wait on each other.
        int r = 0;
        auto term = [&](Sums5& q) {
          const Node& t = T[pos >> 16];
          const GainNode& gt = GT[ph >> kShift];
          const float f = static_cast<float>(pos & 0xFFFF) * kFrac, v = static_cast<float>(*px) - bgf;
          const float g = gt.g + static_cast<float>((ph >> (kShift - 16)) & 0xFFFF) * kFrac * gt.dg;
          // A pixel the model puts at the clip level says nothing about s or α: no weight.
          const float pred = g * (t.mu + f * t.dmu), keep = pred < clipAt && v < censorAt ? g : 0.0f;
          const float u = keep * (t.u + f * t.du), m = keep * (t.m + f * t.dm), e = v - pred;
          q.ea += e * m;
          q.es += e * u;
          q.aa += pred * m;
          q.as += pred * u;
          q.ss += keep * g * (t.p + f * t.dp);
          pos += dpos;
          px += stride;
          ph += dph;
        };
        for (; r + 1 < n; r += 2) {
          term(s0);
          term(s1);
        }
        if (r < n) term(s0);
#endif
        BinSums& B = bins_[b];
        const double ss = static_cast<double>(s0.ss) + s1.ss;
        B.ea += static_cast<double>(s0.ea) + s1.ea;
        B.es += static_cast<double>(s0.es) + s1.es;
        B.aa += static_cast<double>(s0.aa) + s1.aa;
        B.as += static_cast<double>(s0.as) + s1.as;
        B.ss += ss;
        B.pa += ss * a;
        B.count += n;
        B.clipped |= clipped;
      });
  // Per bin, [aa −as; −as ss]·(α, s) = (ea, −es): s = (as·ea − aa·es) / (aa·ss − as²), with the
  // information ss − as²/aa (the bin's amplitude free: an along-line brightness the model g
  // misses, mura or a pixel grid that samples d unevenly on the two sides, no longer reads as a
  // shift; where the bin samples d symmetrically as = 0 and nothing is lost).
  std::vector<double> infos;
  infos.reserve(bins_.size());
  const double expect = 2 * L.h * binLen;
  const auto info = [](const BinSums& B) { return B.aa > 0 ? B.ss - B.as * B.as / B.aa : 0.0; };
  for (const BinSums& B : bins_)
    if (!B.clipped && B.count >= 0.6 * expect && info(B) > 0) infos.push_back(info(B));
  if (infos.empty()) return true;
  std::nth_element(infos.begin(), infos.begin() + infos.size() / 2, infos.end());
  const double med = infos[infos.size() / 2];
  for (const BinSums& B : bins_) {
    const double I = info(B);
    if (B.clipped || B.count < 0.6 * expect || !(I > 0.25 * med)) continue;
    const double sHat = (B.as * B.ea - B.aa * B.es) / (B.aa * B.ss - B.as * B.as);
    out.push_back({B.pa / B.ss, sHat, I});
  }
  return true;
}

}  // namespace mtp::detail
