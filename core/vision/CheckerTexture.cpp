#include "CheckerTexture.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <numbers>
#include <vector>

namespace mtp::detail {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kBin = 1.0 / 16;  // px: profile bin (phase error ≤ π/(16·P), unbiased)

double sinc(double x) { return std::abs(x) < 1e-9 ? 1.0 : std::sin(x) / x; }
double hann(double x) { return x <= 0 || x >= 1 ? 0.0 : std::pow(std::sin(kPi * x), 2); }
/// hann() tabulated for the per-pixel taper (linear interpolation, error < 2e-6).
constexpr int kHannN = 1024;
const std::array<double, kHannN + 2> kHannTable = [] {
  std::array<double, kHannN + 2> t{};
  for (int i = 0; i <= kHannN + 1; ++i) t[i] = hann(static_cast<double>(i) / kHannN);
  return t;
}();
inline double hannFast(double x) {
  constexpr int kN = kHannN;
  const auto& table = kHannTable;
  if (!(x > 0) || x >= 1) return 0.0;
  const double p = x * kN;
  const int i = static_cast<int>(p);
  return table[i] + (p - i) * (table[i + 1] - table[i]);
}
/// Pixel-aperture MTF (unit square) at spatial frequency f (cycles/px) along unit direction d.
double pixelMtf(double f, const Eigen::Vector2d& d) { return sinc(kPi * f * d.x()) * sinc(kPi * f * d.y()); }

/// 1-D profile of one window across one family of LCD lines: per bin Σ w·I and Σ w, bin b at
/// signed coordinate y0 + (b + ½)·kBin; the Hann taper along y is applied when summing.
struct Profile {
  double y0 = 0, lo = 0, len = 1;  // window along y: |y| ∈ [lo, lo + len]
  int sign = 1;
  std::vector<double> si, sw;
  std::vector<double> hsi, hsw;  // Hann-weighted (taper along y), filled by taper()
  int stride = 1;                // bins merged per summed bin (coarse search)
  void taper() {
    hsi.resize(si.size()), hsw.resize(si.size());
    for (std::size_t b = 0; b < si.size(); ++b) {
      const double w = hannFast((sign * (y0 + (b + 0.5) * kBin) - lo) / len);
      hsi[b] = w * si[b], hsw[b] = w * sw[b];
    }
  }
  /// A copy with `k` bins merged (phase error ≤ π·k/(16·P): fine for locating the peak).
  Profile coarse(int k) const {
    Profile c = *this;
    c.stride = k;
    const std::size_t n = (hsi.size() + k - 1) / k;
    c.hsi.assign(n, 0), c.hsw.assign(n, 0);
    for (std::size_t b = 0; b < hsi.size(); ++b) c.hsi[b / k] += hsi[b], c.hsw[b / k] += hsw[b];
    return c;
  }
};

/// Σ_b hann·(SI_b − μ·Sw_b)·e^{−i2πf·y_b} over the profiles (μ = ΣSI/ΣSw, each profile's mean
/// level), and Σ hann·SI, Σ hann·Sw. Without μ the window's own spectrum carries the mean level
/// (lit + black, ≈ 50× the harmonic under heavy blur) to f: on a 26–64 px window, a few periods,
/// that leakage moved the stripe shift by 0.06 px (σ 1.8 px, dim, corner near the frame's edge).
struct Harmonic {
  std::complex<double> z;
  double m = 0, c = 0;
};

Harmonic harmonic(const std::vector<Profile>& ps, double f) {
  Harmonic h;
  for (const Profile& p : ps) {
    const double bw = kBin * p.stride;
    std::complex<double> rot = std::polar(1.0, -2 * kPi * f * (p.y0 + 0.5 * bw));
    const std::complex<double> step = std::polar(1.0, -2 * kPi * f * bw);
    double si = 0, sw = 0;
    for (std::size_t b = 0; b < p.hsi.size(); ++b) si += p.hsi[b], sw += p.hsw[b];
    const double mu = sw > 0 ? si / sw : 0;
    std::complex<double> z = 0;
    for (std::size_t b = 0; b < p.hsi.size(); ++b, rot *= step) z += (p.hsi[b] - mu * p.hsw[b]) * rot;
    h.m += si;
    h.c += sw;
    h.z += z;
  }
  return h;
}

}  // namespace

CheckerTexture measureCheckerTexture(const cv::Mat& img, const LcdGeometry& lcd, const CheckerTextureInput& in,
                                     bool periodOnly) {
  CheckerTexture out;
  const Eigen::Vector2d tA = in.tA.normalized(), tB(-tA.y(), tA.x());
  // yX: coordinate across the stripe-direction edge (along LCD X); yY: across the row edge.
  Eigen::Vector2d nX = in.lcdXAlongA ? tA : tB, nY = in.lcdXAlongA ? tB : tA;
  out.lcdXAlongA = in.lcdXAlongA;
  const double M = in.marginPx;
  const int W = img.cols, H = img.rows;
  auto inside = [&](const Eigen::Vector2d& p) { return p.x() >= 1 && p.y() >= 1 && p.x() <= W - 2 && p.y() <= H - 2; };
  static constexpr std::array<double, 10> kLens{180, 150, 125, 100, 80, 64, 50, 40, 32, 26};

  std::vector<Profile> profX, profY;
  double darkS = 0, darkW = 0, litS = 0, litW = 0;
  long litN = 0, satN = 0;
  for (int q = 0; q < 4; ++q) {
    const int sX = (q & 1) ? -1 : 1, sY = (q & 2) ? -1 : 1;
    // Quadrant in (α, β) = (tA·r, tB·r): signs of the coordinates along A and B.
    const int sA = in.lcdXAlongA ? sX : sY, sB = in.lcdXAlongA ? sY : sX;
    const bool lit = (sA == sB) == in.litSameSign;
    double bestArea = 0, LX = 0, LY = 0;
    for (double lx : kLens)
      for (double ly : kLens) {
        if (lx * ly <= bestArea) continue;
        bool ok = true;
        for (double x : {M, M + lx})
          for (double y : {M, M + ly}) ok = ok && inside(in.x0 + sX * x * nX + sY * y * nY);
        if (ok) bestArea = lx * ly, LX = lx, LY = ly;
      }
    if (bestArea <= 0) continue;
    // Bounding box of the window in the image.
    double u0 = 1e18, u1 = -1e18, v0 = 1e18, v1 = -1e18;
    for (double x : {M, M + LX})
      for (double y : {M, M + LY}) {
        const Eigen::Vector2d p = in.x0 + sX * x * nX + sY * y * nY;
        u0 = std::min(u0, p.x()), u1 = std::max(u1, p.x()), v0 = std::min(v0, p.y()), v1 = std::max(v1, p.y());
      }
    Profile px, py;
    px.sign = sX, px.lo = M, px.len = LX, px.y0 = sX > 0 ? M : -(M + LX);
    py.sign = sY, py.lo = M, py.len = LY, py.y0 = sY > 0 ? M : -(M + LY);
    const int nbX = static_cast<int>(LX / kBin) + 1, nbY = static_cast<int>(LY / kBin) + 1;
    if (lit) {
      px.si.assign(nbX, 0), px.sw.assign(nbX, 0), py.si.assign(nbY, 0), py.sw.assign(nbY, 0);
    }
    const int step = lit ? in.pixelStep : 2 * in.pixelStep;  // dark windows only give the dark level
    for (int v = static_cast<int>(std::ceil(v0)); v <= static_cast<int>(std::floor(v1)); v += step) {
      const std::uint8_t* row = img.ptr<std::uint8_t>(v);
      const double ru = static_cast<int>(std::ceil(u0)) - in.x0.x(), rv = v - in.x0.y();
      double x = nX.x() * ru + nX.y() * rv, y = nY.x() * ru + nY.y() * rv;
      for (int u = static_cast<int>(std::ceil(u0)); u <= static_cast<int>(std::floor(u1));
           u += step, x += step * nX.x(), y += step * nY.x()) {
        const double ax = sX * x - M, ay = sY * y - M;
        if (ax <= 0 || ay <= 0 || ax >= LX || ay >= LY) continue;
        const double I = row[u];
        const double wx = hannFast(ax / LX), wy = hannFast(ay / LY);
        if (!lit) {
          darkS += wx * wy * I, darkW += wx * wy;
          continue;
        }
        litS += wx * wy * I, litW += wx * wy;
        ++litN;
        satN += row[u] >= 255;
        const int bx = std::clamp(static_cast<int>((x - px.y0) / kBin), 0, nbX - 1);
        const int by = std::clamp(static_cast<int>((y - py.y0) / kBin), 0, nbY - 1);
        px.si[bx] += wy * I, px.sw[bx] += wy;
        py.si[by] += wx * I, py.sw[by] += wx;
      }
    }
    if (lit) {
      px.taper(), py.taper();
      profX.push_back(std::move(px)), profY.push_back(std::move(py));
    }
  }
  if (profX.empty() || litW <= 0) {
    out.why = "no lit quadrant leaves room for the texture analysis";
    return out;
  }
  out.darkDn = darkW > 0 ? darkS / darkW : 0;
  out.litDn = litS / litW;
  out.saturatedFraction = static_cast<double>(satN) / std::max(1L, litN);
  const double step = out.litDn - out.darkDn;
  if (!(step > 5)) {
    out.why = "lit and dark windows do not differ";
    return out;
  }

  // Row pitch: the strongest harmonic within ± tolerance of the nominal (log-parabola refine) on
  // each axis; which axis is LCD Y is decided below.
  const bool known = in.knownUmPerPx > 0;
  const double f0 = (known ? in.knownUmPerPx : in.umPerPxNominal) / lcd.pitchVUm;
  auto peak = [&](const std::vector<Profile>& fine, double& fBest) {
    std::vector<Profile> prof, grid;
    for (const Profile& p : fine) prof.push_back(p.coarse(4)), grid.push_back(p.coarse(16));
    const int nGrid = known ? 6 : 24;  // ±1.5 % lies inside the main lobe: a few points suffice
    const double span = (known ? 0.015 : in.pitchTolerance) * f0, df = 2 * span / nGrid;
    std::array<double, 25> mags{};
    int best = 0;
    // The grid on 1 px bins (their sinc(πf) ≥ 0.96 at the row pitch varies < 0.1 % across the
    // span: the same peak), the refinement on 1/4 px bins.
    for (int i = 0; i <= nGrid; ++i) {
      mags[i] = std::abs(harmonic(grid, f0 - span + i * df).z);
      if (mags[i] > mags[best]) best = i;
    }
    fBest = f0 - span + best * df;
    if (best == 0 || best == nGrid) return 0.0;
    // Two log-parabola steps: on the grid, then on ±df/4 about the first vertex.
    for (double h : {df, 0.25 * df}) {
      const double m0 = std::abs(harmonic(prof, fBest - h).z), m1 = std::abs(harmonic(prof, fBest).z),
                   m2 = std::abs(harmonic(prof, fBest + h).z);
      if (!(m0 > 0 && m1 > 0 && m2 > 0)) break;
      const double l0 = std::log(m0), l1 = std::log(m1), l2 = std::log(m2), den = l0 - 2 * l1 + l2;
      if (!(den < 0)) break;
      fBest += std::clamp(0.5 * h * (l0 - l2) / den, -h, h);
    }
    return std::abs(harmonic(prof, fBest).z);
  };
  // Which axis is LCD Y: not the stronger harmonic (stripe weights 0.4–1.0 make the stripes' first
  // harmonic up to twice the rows'), but its phase. The rows are symmetric about their centres and
  // the corner is a row's top edge, so about the row line a₁ is real and negative (phase π) for
  // either polarity and direction of nY; the stripes' a₁ ∝ Σ w_k e^{−i2π(k+½)/3} has the phase of
  // the weights' asymmetry, π only when w₀ = w₂ < w₁ (then b = 0 and the choice does not move the
  // corner). Candidates: harmonics of at least a quarter of the stronger one (the rows' |a₁|/m =
  // |sinc(π f_r)| ≥ 0.17·H always is); of those, the one nearer phase π is the rows.
  auto rowPhaseCost = [](std::complex<double> z) { return std::abs(std::arg(-z)); };
  double fY = 0, fAlt = 0;
  double magY = 0, magAlt = 0;
  magY = peak(profY, fY);
  if (known) {
    fAlt = in.knownUmPerPx / lcd.pitchHUm;
    magAlt = std::abs(harmonic(profX, fAlt).z);
  } else {
    magAlt = peak(profX, fAlt);
  }
  const double magMax = std::max(magY, magAlt);
  const bool yCandidate = magY >= 0.25 * magMax, altCandidate = magAlt >= 0.25 * magMax;
  const double costY = rowPhaseCost(harmonic(profY, fY).z), costAlt = rowPhaseCost(harmonic(profX, fAlt).z);
  out.rowPhaseCost = costY;
  out.stripePhaseCost = costAlt;
  // Decisive only when the other axis is nearer π by a margin (a coarse line ~0.2 px off turns
  // the rows' phase by ~0.2 rad) and the lit windows are mostly unclipped (a flat clipped window's
  // harmonics are noise); else the hint (the lit diagonal with the setup's polarity) stands.
  constexpr double kPhaseMargin = 0.15;
  const bool altIsRows =
      magMax > 0 && out.saturatedFraction < 0.5 && altCandidate && (!yCandidate || costAlt + kPhaseMargin < costY);
  if (known && altIsRows) {
    // The fitted lines' texture says the axes are the other way round (CheckerEstimator refits).
    out.axesContradicted = true;
  } else if (!known && altIsRows) {
    std::swap(out.rowPhaseCost, out.stripePhaseCost);
    // The hint had the axes the other way round (e.g. the other polarity).
    std::swap(profX, profY);
    std::swap(nX, nY);
    fY = fAlt;
    out.lcdXAlongA = !in.lcdXAlongA;
  }
  out.nX = nX;
  const bool peakFound = std::max(magY, magAlt) > 0;
  const Harmonic hy = harmonic(profY, fY);
  const double rowFillGain = std::abs(sinc(kPi * lcd.rowFill));
  out.umPerPx = fY * lcd.pitchVUm;
  out.periodYPx = 1 / fY;
  const double fX = out.umPerPx / lcd.pitchHUm;
  out.periodXPx = 1 / fX;
  const double normY = hy.m - out.darkDn * hy.c;
  out.mtfY = rowFillGain > 1e-3 && normY > 0 ? std::abs(hy.z) / normY / rowFillGain : 0;
  const double pixY = pixelMtf(fY, nY), pixX = pixelMtf(fX, nX);
  const double g = out.mtfY / pixY;
  const double sigma2 = g > 0 && g < 1 ? -std::log(g) / (2 * kPi * kPi * fY * fY) : 0;
  out.blurSigmaPx = std::sqrt(sigma2);
  out.mtfX = std::exp(-2 * kPi * kPi * sigma2 * fX * fX) * pixX;
  // A row harmonic below 1 % of the ideal is window leakage of a texture-less frame, not the rows.
  out.pitchMeasured = peakFound && out.mtfY > 0.01;
  if (!out.pitchMeasured) {
    out.why = "no row texture near the nominal pitch";
    return out;
  }
  if (periodOnly) {
    out.ok = true;
    return out;
  }
  // Clipping flattens the brightest stripes; up to ~85 % of the window clipped, the unclipped
  // pixels' â₁ still gives b to within ~0.1 px (issue-3 saturated held-out, 0.5–0.82 clipped:
  // 0.12–0.25 px uncorrected → 0.01–0.09 px); beyond that it is refused (b stays uncorrected).
  // Empirical threshold: b is not modelled under clipping.
  if (out.saturatedFraction > 0.85) {
    out.why = "lit quadrants are saturated: the stripe texture is clipped";
    return out;
  }
  if (out.mtfY < 0.02) {
    out.why = "texture too blurred to measure the stripe weights";
    return out;
  }
  // Stripe shift: e = −b(e), b(e) = β·Im(Q(0)·e^{i2πf e})/H_X, Q = â₁/m about the current line.
  const Harmonic hx = harmonic(profX, fX);
  const double normX = hx.m - out.darkDn * hx.c;
  if (!(normX > 0)) {
    out.why = "no lit texture across the stripe edge";
    return out;
  }
  const std::complex<double> q = hx.z / normX;
  const double P = out.periodXPx;
  const double beta = 2 * P / (3 * std::sqrt(3.0) * sinc(kPi * lcd.stripeFill / 3)) / out.mtfX;
  double e = 0;
  for (int it = 0; it < 8; ++it) e = -in.shiftScale * beta * std::imag(q * std::polar(1.0, 2 * kPi * fX * e));
  if (!(std::abs(e) < P / 3)) {
    out.why = "stripe shift out of range";
    return out;
  }
  out.shiftPx = e;
  // σ of e from the texture's own noise (read noise, shot noise, the LCD's mura, PRNU): its level
  // in the spectrum at 0.65 and 1.35 × fX (between the harmonics, ≥ 5 Hann bins off the peak on a
  // 100 px window) stands for that at fX; Im(q) carries half of |z|², and e moves by β per Im(q).
  double off2 = 0;
  for (double k : {0.65, 1.35}) off2 += std::norm(harmonic(profX, k * fX).z) / (normX * normX);
  out.shiftSigmaPx = in.shiftScale * beta * std::sqrt(0.25 * off2);
  out.ok = true;
  return out;
}

}  // namespace mtp::detail
