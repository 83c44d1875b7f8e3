#include "mtp/vision/CheckerEstimator.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <numbers>
#include <opencv2/imgproc.hpp>

#include "CheckerClippedEdge.h"
#include "CheckerEdgeKernel.h"
#include "CheckerTexture.h"
#include "EstimatorInternals.h"
#include "StandardNormal.h"
#include "mtp/vision/CoarseLines.h"
#include "mtp/vision/GaussianLogFit.h"
#include "mtp/vision/VisionErrc.h"

namespace mtp {
namespace {

using namespace detail;

/// Lit-window fraction at 255 above which the edges are treated as clipped (blooming).
constexpr double kClippedFraction = 0.01;

Result<PoseEstimate> fail(std::error_code code, std::string message) {
  return Result<PoseEstimate>::fail(code, std::move(message));
}

// Dark and lit levels of a checker frame (both cover large areas): 10 % and 90 % quantiles.
struct CheckerLevels {
  double dark = 0, lit = 0, noise = 1;
};

CheckerLevels levels(const cv::Mat& img) {
  std::array<std::uint32_t, 256> hist{};
  const int step = img.total() > 100000 ? 2 : 1;
  std::uint64_t n = 0;
  for (int v = 0; v < img.rows; v += step) {
    const std::uint8_t* row = img.ptr<std::uint8_t>(v);
    for (int u = 0; u < img.cols; u += step) ++hist[row[u]];
  }
  for (auto h : hist) n += h;
  auto q = [&](double f) {
    double acc = 0;
    for (int i = 0; i < 256; ++i) {
      acc += hist[i];
      if (acc >= f * static_cast<double>(n)) return static_cast<double>(i);
    }
    return 255.0;
  };
  CheckerLevels l;
  l.dark = q(0.10);
  l.lit = q(0.90);
  l.noise = std::max(0.5, (q(0.10) - q(0.02)) / 1.48);
  return l;
}

// Level crossings of `mid` along one row/column of a float image → sub-pixel points.
void scanCrossings(const float* data, std::ptrdiff_t stride, int len, int margin, double mid, double fixed, bool alongU,
                   std::vector<Eigen::Vector2d>& out) {
  for (int i = margin; i + 1 < len - margin; ++i) {
    const double a = data[i * stride] - mid, b = data[(i + 1) * stride] - mid;
    if ((a < 0) == (b < 0)) continue;
    const double x = i + a / (a - b);
    out.push_back(alongU ? Eigen::Vector2d(x, fixed) : Eigen::Vector2d(fixed, x));
  }
}

/// The kernel for (P, h) rounded to 1/128 px and 1/8 px (box-width error ≤ 0.06 % of P: the
/// leftover texture harmonic < 1e-3), from a small per-thread cache (building one costs ~0.2 ms).
std::shared_ptr<const CheckerEdgeKernel> cachedKernel(double P, double h, double sigma) {
  struct Entry {
    double P = -1, h = -1, sigma = -1;
    std::shared_ptr<const CheckerEdgeKernel> k;
  };
  thread_local std::array<Entry, 6> cache;
  thread_local std::size_t next = 0;
  P = std::round(P * 128) / 128;
  h = std::round(h * 8) / 8;
  for (const Entry& e : cache)
    if (e.k && e.P == P && e.h == h && e.sigma == sigma) return e.k;
  Entry& e = cache[next++ % cache.size()];
  e = {P, h, sigma, std::make_shared<const CheckerEdgeKernel>(P, h, sigma)};
  return e.k;
}

/// ρ = (t̂ − e)/b of the kernel `ker` on the stripe-direction edge: the line it finds sits at
/// e + ρ·b, b the stripe-weight shift (CheckerTexture). A band that cuts the blurred tails of the
/// outer stripes moves t̂ by a further multiple of the same stripe asymmetry that makes b (full
/// band + 1.5σ: ρ ≈ 1.01; + 0.25σ: ≈ 1.1). ρ from the 1-D model of the lit half-plane: stripes
/// of fill f centred in their thirds, weights (1 − ε, 1, 1 + ε) (b = 2εP/9), through N(0, σ²),
/// σ² = blur² + 1/12 (the pixel aperture box(|cos φ|) ∗ box(|sin φ|) along the normal has variance
/// (cos²φ + sin²φ)/12), sampled at 1/16 px. ~0.1 ms: cached per thread for (kernel, P, σ).
double stripeShiftScaleUncached(const CheckerEdgeKernel& ker, double P, double fill, double sigma) {
  const double third = P / 3, eps = 0.1, s = std::max(sigma, 1e-3), is = 1 / s;
  auto profile = [&](double u, double e0, double e2) {
    double v = 0;  // stripes j ≥ 0 lit; those more than 9σ off u add nothing
    for (int j = std::max(0, static_cast<int>((u - 9 * s) / third) - 1); j < 64; ++j) {
      const double a0 = (j + 0.5 * (1 - fill)) * third, a1 = (j + 0.5 * (1 + fill)) * third;
      if (a0 > u + 8 * s) break;
      const double w = j % 3 == 0 ? e0 : j % 3 == 2 ? e2 : 1.0;
      v += w * (StandardNormal::cdf((u - a0) * is) - StandardNormal::cdf((u - a1) * is));
    }
    return v;
  };
  constexpr double kStep = 1.0 / 16;
  std::vector<double> ts, kws, dws;  // the kernel at its samples
  for (double t = -ker.support(); t <= ker.support(); t += kStep) {
    double kw, dw;
    ker.eval(t, kw, dw);
    ts.push_back(t), kws.push_back(kw), dws.push_back(dw);
  }
  auto centre = [&](double e0, double e2) {
    double c = 0;
    for (int it = 0; it < 6; ++it) {
      double num = 0, den = 0;
      for (std::size_t i = 0; i < ts.size(); ++i) {
        const double I = profile(c + ts[i], e0, e2);
        num += I * kws[i], den += I * dws[i];
      }
      if (!(std::abs(den) > 0)) return 0.0;
      c += num / den;
      if (std::abs(num / den) < 1e-9) break;
    }
    return c;
  };
  const double b = 2 * eps * P / 9;
  const double rho = (centre(1 - eps, 1 + eps) - centre(1, 1)) / b;
  return std::isfinite(rho) ? std::clamp(rho, 0.5, 1.5) : 1.0;
}

double stripeShiftScale(const std::shared_ptr<const CheckerEdgeKernel>& ker, double P, double fill, double sigma) {
  struct Entry {
    std::shared_ptr<const CheckerEdgeKernel> k;
    double P = -1, fill = -1, sigma = -1, rho = 1;
  };
  thread_local std::array<Entry, 6> cache;
  thread_local std::size_t next = 0;
  sigma = std::round(sigma * 64) / 64;
  for (const Entry& e : cache)
    if (e.k == ker && e.P == P && e.fill == fill && e.sigma == sigma) return e.rho;
  Entry& e = cache[next++ % cache.size()];
  e = {ker, P, fill, sigma, stripeShiftScaleUncached(*ker, P, fill, sigma)};
  return e.rho;
}

/// One line's band: per bin of `binLen` along the line, Σ I·K(d), Σ I·D(d), Σ a and the pixel
/// count; d = n·(p − o), a = t·(p − o). Pixels with |a| < exclusion are left out (corner, dots).
void edgeBand(const cv::Mat& img, const Eigen::Vector2d& o, const Eigen::Vector2d& t, const Eigen::Vector2d& n,
              const CheckerEdgeKernel& ker, double exclusion, double binLen, int outerStep,
              std::vector<BinPoint>& out) {
  const double sup = ker.support();
  const double aMax = std::hypot(img.cols, img.rows) + 2;
  const int nb = static_cast<int>(2 * aMax / binLen) + 2;
  struct Acc {
    double num = 0, den = 0, sa = 0, count = 0;
  };
  std::vector<Acc> bins(nb);
  const double tSign = t.dot(Eigen::Vector2d(-n.y(), n.x())) >= 0 ? 1.0 : -1.0;
  walkBand(
      img, o, n, sup, exclusion,
      [&](double d, double a, int I) {
        a *= tSign;  // walkBand's a runs along n rotated +90°, t may be the opposite way
        double kw, dw;
        ker.eval(d, kw, dw);
        // Tent binning: bin i (centre (i + ½)·binLen − aMax) takes 1 − |Δ|/binLen of each pixel, so
        // every bin sees a smooth window along the line and its sum over the pixel grid has no
        // coverage jitter (a hard-edged bin's pixel count per d-slice beats with the line angle).
        const double x = (a + aMax) / binLen - 0.5;
        const int i0 = static_cast<int>(std::floor(x));
        const double f = x - i0;
        for (int q = 0; q < 2; ++q) {
          const int bi = i0 + q;
          if (bi < 0 || bi >= nb) continue;
          const double w = q == 0 ? 1 - f : f;
          Acc& b = bins[bi];
          b.num += w * I * kw;
          b.den += w * I * dw;
          b.sa += w * a;
          b.count += w;
        }
      },
      outerStep);
  // Bins whose band rectangle leaves the image, sparse bins and faint bins are dropped.
  out.clear();
  const double expect = 2 * sup * binLen / outerStep;
  auto inside = [&](const Eigen::Vector2d& p) {
    return p.x() >= 0 && p.y() >= 0 && p.x() <= img.cols - 1 && p.y() <= img.rows - 1;
  };
  std::vector<double> dens;
  for (int i = 0; i < nb; ++i) {
    const Acc& b = bins[i];
    if (b.count < 0.9 * expect || b.den == 0) continue;
    const double a0 = (i - 0.5) * binLen - aMax, a1 = a0 + 2 * binLen;  // the tent's support
    if (std::min(std::abs(a0), std::abs(a1)) < exclusion + 1 || (a0 < 0 && a1 > 0)) continue;
    if (!inside(o + a0 * t - sup * n) || !inside(o + a0 * t + sup * n) || !inside(o + a1 * t - sup * n) ||
        !inside(o + a1 * t + sup * n))
      continue;
    out.push_back({b.sa / b.count, b.num / b.den, b.den * b.den / b.count});
    dens.push_back(std::abs(b.den) / b.count);
  }
  if (dens.empty()) return;
  std::vector<double> sorted = dens;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  const double med = sorted[sorted.size() / 2];
  std::size_t w = 0;
  for (std::size_t i = 0; i < out.size(); ++i)
    if (dens[i] > 0.25 * med) out[w++] = out[i];
  out.resize(w);
}

/// Clipping blooms an edge towards its dark side, so the two halves of one checker edge (lit on
/// opposite sides of the corner) move by ±δ along the normal and the corner stays where it was;
/// a single straight line through unequal halves would turn that step into an offset at the
/// corner. Fits d = c + s·a + δ·sign(a) (weights w) and removes δ·sign(a) from the points.
void removeHalfStep(std::vector<BinPoint>& pts) {
  Eigen::Matrix3d n = Eigen::Matrix3d::Zero();
  Eigen::Vector3d r = Eigen::Vector3d::Zero();
  for (const BinPoint& p : pts) {
    const Eigen::Vector3d x(1, p.a, p.a < 0 ? -1 : 1);
    n += p.w * x * x.transpose();
    r += p.w * p.d * x;
  }
  if (std::abs(n.determinant()) < 1e-12 * std::pow(n.trace(), 3)) return;
  const double delta = n.ldlt().solve(r)[2];
  if (!std::isfinite(delta)) return;
  for (BinPoint& p : pts) p.d -= p.a < 0 ? -delta : delta;
}

/// Improved Method 2 from the coarse corner: (1) which quadrants are lit and which line runs along
/// the stripes; (2) the LCD pitch and blur from the row texture (CheckerTexture); (3) passes of
/// texture-free, pixel-phase-free edge points (CheckerEdgeKernel) in bins along both lines and the
/// joint perpendicular-constrained fit; (4) the stripe-weight shift of the stripe-direction edge.
Result<Eigen::Vector2d> refineEdges(const EstimatorConfig& cfg, const cv::Mat& img, const cv::Mat& smooth,
                                    double contrastDn, Eigen::Vector2d x0, double& theta, PoseEstimate& pe,
                                    EstimateOverlay* overlay) {
  const auto& opt = cfg.options;
  const double s0 = cfg.camera.umPerPx();
  const double pNom = std::max(cfg.lcd.pitchHUm, cfg.lcd.pitchVUm) / s0;
  const double pMin = std::min(cfg.lcd.pitchHUm, cfg.lcd.pitchVUm) / s0;
  if (!(pMin >= 2.5 && pNom <= 100))
    return Result<Eigen::Vector2d>::fail(VisionErrc::BadSetup,
                                         "LCD pitch of " + std::to_string(pMin) + "…" + std::to_string(pNom) +
                                             " image px per LCD pixel is outside 2.5…100 (setup's pitch, "
                                             "pixel size and M⁻¹)");
  // (1) Lit diagonal: box-smoothed levels along the four diagonals, 2…12 pitches out, their median
  // per quadrant (a bright spot on a dark diagonal covers a sample or two: its mean made a dim
  // checker's quadrants "not alternate"). With the polarity and mirror this gives a first guess of
  // which line runs along LCD X; the texture (rows modulate more than stripe weights) has the last
  // word, so a wrong polarity is harmless.
  std::array<double, 4> qm{};
  {
    const Eigen::Vector2d tA(std::cos(theta), std::sin(theta)), tB(-tA.y(), tA.x());
    std::vector<double> vals;
    for (int q = 0; q < 4; ++q) {
      const double sa = (q & 1) ? -1 : 1, sb = (q & 2) ? -1 : 1;
      vals.clear();
      for (int k = 2; k <= 12; ++k) {
        const Eigen::Vector2d p = x0 + k * pNom * std::sqrt(0.5) * (sa * tA + sb * tB);
        if (p.x() < 0 || p.y() < 0 || p.x() > img.cols - 1 || p.y() > img.rows - 1) continue;
        vals.push_back(smooth.at<float>(static_cast<int>(std::lround(p.y())), static_cast<int>(std::lround(p.x()))));
      }
      if (vals.empty())
        return Result<Eigen::Vector2d>::fail(VisionErrc::OneLine, "the corner's quadrants are not all visible");
      std::sort(vals.begin(), vals.end());
      const std::size_t m = vals.size() / 2;
      qm[q] = vals.size() % 2 ? vals[m] : 0.5 * (vals[m - 1] + vals[m]);
    }
  }
  // Quadrants 0 (+,+) and 3 (−,−) share a sign; 1 and 2 do not.
  const bool litSameSign = qm[0] + qm[3] > qm[1] + qm[2];
  const double litMin = litSameSign ? std::min(qm[0], qm[3]) : std::min(qm[1], qm[2]);
  const double darkMax = litSameSign ? std::max(qm[1], qm[2]) : std::max(qm[0], qm[3]);
  // A checker's two lit quadrants both stand above both dark ones by most of the contrast; a
  // single bright rectangle's corner, noise or a texture does not.
  if (litMin - darkMax < 0.5 * contrastDn)
    return Result<Eigen::Vector2d>::fail(VisionErrc::NoTarget,
                                         "no checker: the quadrants around the corner do not alternate");
  const bool flip = (cfg.layout.polarity == TargetPolarity::BlackOnWhite) != cfg.camera.mirror;
  CheckerTextureInput tin;
  tin.lcdXAlongA = litSameSign != flip;
  tin.litSameSign = litSameSign;
  tin.umPerPxNominal = s0;
  tin.pitchTolerance = opt.magnificationTolerance;
  tin.marginPx = 5.5 * pNom * (1 + opt.magnificationTolerance);

  // (2) Pitch and blur (fall back to the nominal pitch), (3) the edge fit; once more with the axes
  // swapped when the texture about the fitted lines contradicts those of the coarse lines (the row
  // harmonic's phase, CheckerTexture, is decisive only about lines within ~0.1 px).
  CheckerTexture tex0;
  bool haveTex = false, clipped = false;
  double pX = 0, pY = 0, blur = 1, exclusion = 0;
  std::shared_ptr<const CheckerEdgeKernel> kerA, kerB;
  std::vector<BinPoint> ptsA, ptsB;
  JointFit jf;
  int passes = 0;
  bool converged = false;
  for (int attempt = 0; attempt < 2; ++attempt) {
    tin.x0 = x0;
    tin.tA = Eigen::Vector2d(std::cos(theta), std::sin(theta));
    tin.pixelStep = 2;
    tex0 = measureCheckerTexture(img, cfg.lcd, tin, true);
    haveTex = tex0.ok && tex0.pitchMeasured;
    if (haveTex) tin.lcdXAlongA = tex0.lcdXAlongA;
    pX = haveTex ? tex0.periodXPx : cfg.lcd.pitchHUm / s0;
    pY = haveTex ? tex0.periodYPx : cfg.lcd.pitchVUm / s0;
    blur = std::clamp(haveTex ? tex0.blurSigmaPx : 1.0, 0.5, opt.maxBlurSigmaPx);
    // Band half-width h: the box's P/2, 3σκ and 1.5 σ of the blur. Narrower bands are less noisy
    // (K's end lobes ≈ h/P carry the noise and the mura); 1.5 σ still keeps the truncation of the
    // blurred, stripe-asymmetric transition below 0.005 px (noiseless frames, σ up to 2.5 px).
    // The row edge's transition is symmetric about the edge (rows centred in their pitch, so the
    // box-smoothed derivative p(y + P/2)/P is even about e): truncating it symmetrically leaves no
    // bias, and there h = P/2 + 3σκ whatever the blur. Only when the texture fixed which line is
    // the row edge, and not on clipped frames (bloom makes each half asymmetric; removeHalfStep
    // needs the full transition). Own renders (held-out poses), unclipped frames, row-edge error
    // seeds 21/22/23: 0.0111/0.0111/0.0102 → 0.0074/0.0074/0.0075 px RMS; seed 21 noiseless, blur
    // on a 4× grid: 0.0037 → 0.0031 (the narrower band costs no bias).
    clipped = tex0.saturatedFraction > kClippedFraction;
    constexpr double kSigmaK = 0.5;
    // The stripe edge keeps + 1.5σ: a band that cuts its blurred tails moves it by a multiple of
    // b that the model's ρ (stripeShiftScale) gives only to first order in the stripe weights'
    // asymmetry, off by up to 0.04 px under heavy blur for weights far from equal.
    auto kernelFor = [&](double P, bool rowEdge) {
      const double blurPart = haveTex && !clipped && rowEdge ? 0.0 : 1.5 * blur;
      return cachedKernel(P, 0.5 * P + 3 * kSigmaK + blurPart, kSigmaK);
    };
    // Line A (along tA, normal tB) crosses LCD X when B is the stripe-direction edge, and vice versa.
    kerA = kernelFor(tin.lcdXAlongA ? pY : pX, tin.lcdXAlongA);
    kerB = kernelFor(tin.lcdXAlongA ? pX : pY, !tin.lcdXAlongA);
    // Along each line, leave out the corner (the other edge crosses the band) and the reference
    // dots the layout may draw within 5 LCD pixels of it (drawn even when the setup lists none).
    exclusion = std::max(std::max(kerA->support(), kerB->support()) + 2, 5.5 * std::max(pX, pY));

    // Clipped lit quadrants (`clipped`): the edge halves bloom apart (removeHalfStep).
    // (3) Edge points and the joint fit, re-centred each pass.
    constexpr double binA = 4.0, binB = 4.0;  // px along the line per edge point
    passes = 0;
    converged = false;
    const int nPasses = std::max(1, opt.refinePasses);
    for (int pass = 0; pass < nPasses; ++pass) {
      passes = pass + 1;
      const Eigen::Vector2d tA(std::cos(theta), std::sin(theta)), tB(-tA.y(), tA.x());
      // The passes before the last only re-centre the bands on the lines (the kernel's estimate does
      // not depend on where the band sits within ~0.1 px): every other pixel row is enough for them.
      const int outerStep = pass + 1 < nPasses ? 4 : 1;
      edgeBand(img, x0, tA, tB, *kerA, exclusion, binA, outerStep, ptsA);
      edgeBand(img, x0, tB, -tA, *kerB, exclusion, binB, outerStep, ptsB);
      if (clipped) removeHalfStep(ptsA), removeHalfStep(ptsB);
      if (ptsA.size() < 6 || ptsB.size() < 6)
        return Result<Eigen::Vector2d>::fail(VisionErrc::OneLine, "too little of one edge is visible for the fit");
      jf = jointPerpendicularFit(ptsA, ptsB);
      if (!jf.ok) return Result<Eigen::Vector2d>::fail(VisionErrc::FitFailed, "edge fit is degenerate");
      if (pass > 0 && !(jf.rms < 1.5))
        return Result<Eigen::Vector2d>::fail(VisionErrc::NoTarget, "no straight checker edges (edge points scatter " +
                                                                       std::to_string(jf.rms) + " px about the lines)");
      theta += jf.sol[2];
      const Eigen::Vector2d nA(-std::sin(theta), std::cos(theta)), nB(-std::cos(theta), -std::sin(theta));
      x0 += jf.sol[0] * nA + jf.sol[1] * nB;
      if (!insideImage(x0, img.cols, img.rows))
        return Result<Eigen::Vector2d>::fail(VisionErrc::IntersectionOutside, "the edges intersect outside the image");
      // Settled: the last pass moved the lines by less than the band's insensitivity range (its
      // move is then the full-resolution points' own scatter about the half-sampled ones).
      converged = std::abs(jf.sol[2]) < 1e-3 && std::abs(jf.sol[0]) < 0.05 && std::abs(jf.sol[1]) < 0.05;
    }
    // No check when it cannot contradict: clipped windows (the texture does not decide there) or
    // a phase decision clear about the coarse lines (each phase within ~0.3 rad of its value).
    if (attempt > 0 || !haveTex || tex0.saturatedFraction >= 0.5 || tex0.stripePhaseCost - tex0.rowPhaseCost > 0.6)
      break;
    tin.x0 = x0;
    tin.tA = Eigen::Vector2d(std::cos(theta), std::sin(theta));
    tin.knownUmPerPx = tex0.umPerPx;
    if (!measureCheckerTexture(img, cfg.lcd, tin, true).axesContradicted) break;
    tin.lcdXAlongA = !tin.lcdXAlongA;
  }
  // (4) Stripe-weight shift of the stripe-direction edge (moves the corner along LCD ±X).
  tin.x0 = x0;
  tin.tA = Eigen::Vector2d(std::cos(theta), std::sin(theta));
  tin.knownUmPerPx = haveTex ? tex0.umPerPx : 0;
  tin.pixelStep = 2;
  // On a clipped frame the stripe-direction edge comes from the unclipped feet of its two halves
  // (CheckerClippedEdge: the bloom of each half depends on the weight of the stripe next to the
  // edge, which the clipped lit side no longer shows); the texture's b is the fallback. Own renders,
  // gain 120–1400, 220 clipped frames: 0.107 → 0.026 px RMS.
  ClippedEdgeFit cf;
  Eigen::Vector2d nStripe = Eigen::Vector2d::Zero();
  if (clipped) {
    ClippedEdgeInput ci;
    ci.x0 = x0;
    ci.n = nStripe = tin.lcdXAlongA ? tin.tA : Eigen::Vector2d(-tin.tA.y(), tin.tA.x());
    ci.exclusion = exclusion;
    ci.periodPx = pX;
    ci.stripeFill = cfg.lcd.stripeFill;
    ci.sigmaPx = blur;
    ci.maxSigmaPx = opt.maxBlurSigmaPx;
    ci.pitchHUm = cfg.lcd.pitchHUm, ci.pitchVUm = cfg.lcd.pitchVUm;
    ci.umPerPxNominal = s0;
    ci.pitchTolerance = opt.magnificationTolerance;
    ci.rowFill = cfg.lcd.rowFill;
    cf = fitClippedStripeEdge(img, ci);
  }
  // M⁻¹ from the row pitch: on a clipped frame from the rows seen along the stripe edge's feet
  // (the clipped lit windows' harmonic can lock on a wrong peak: 287×240 renders −7 %, feet 0.05 %),
  // else from the lit windows' row texture (measured again about the fitted lines; not needed when
  // the clipped fit gave both the shift and M⁻¹).
  double shiftSigma = 0;
  Eigen::Vector2d shiftNormal = Eigen::Vector2d::UnitX();
  if (cf.ok) x0 += cf.offsetPx * nStripe, shiftSigma = cf.offsetSigmaPx, shiftNormal = nStripe;
  if (cf.ok && cf.umPerPx > 0) {
    pe.invMagnification = cf.umPerPx / cfg.camera.pixelUm;
  } else {
    if (haveTex && !clipped)
      tin.shiftScale =
          stripeShiftScale(tin.lcdXAlongA ? kerB : kerA, pX, cfg.lcd.stripeFill, std::sqrt(blur * blur + 1.0 / 12));
    const CheckerTexture tex = measureCheckerTexture(img, cfg.lcd, tin, false);
    if (!cf.ok && tex.ok) x0 += tex.shiftPx * tex.nX, shiftSigma = tex.shiftSigmaPx, shiftNormal = tex.nX;
    if (tex.pitchMeasured) pe.invMagnification = tex.umPerPx / cfg.camera.pixelUm;
  }

  pe.quality.pointsLine1 = static_cast<int>(std::count(jf.keepA.begin(), jf.keepA.end(), 1));
  pe.quality.pointsLine2 = static_cast<int>(std::count(jf.keepB.begin(), jf.keepB.end(), 1));
  if (!tin.lcdXAlongA) std::swap(pe.quality.pointsLine1, pe.quality.pointsLine2);
  pe.quality.rejectedPoints = jf.rejected;
  pe.quality.residualRmsPx = jf.rms;
  pe.quality.newtonIterations = passes;
  pe.quality.converged = converged;
  pe.covPx = poseCovariance(jointFitCovariance(ptsA, ptsB, jf.keepA, jf.keepB, jf.sol, 0, clipped), theta);
  // The stripe edge's correction is a measurement of its own, independent of the edges' noise: its
  // variance along the stripe edge's normal (the clipped feet fit, else the texture's shift).
  if (shiftSigma > 0) pe.covPx.topLeftCorner<2, 2>() += shiftSigma * shiftSigma * shiftNormal * shiftNormal.transpose();
  if (overlay) {
    const Eigen::Vector2d tA(std::cos(theta), std::sin(theta)), tB(-tA.y(), tA.x());
    overlay->line1 = {x0, tA};
    overlay->line2 = {x0, tB};
    for (std::size_t i = 0; i < ptsA.size(); ++i)
      (jf.keepA[i] ? overlay->points1 : overlay->rejected).push_back(x0 + ptsA[i].a * tA + ptsA[i].d * tB);
    for (std::size_t i = 0; i < ptsB.size(); ++i)
      (jf.keepB[i] ? overlay->points2 : overlay->rejected).push_back(x0 + ptsB[i].a * tB - ptsB[i].d * tA);
  }
  return x0;
}

}  // namespace

CheckerEstimator::CheckerEstimator(EstimatorConfig config) : config_(std::move(config)) {}

Result<PoseEstimate> CheckerEstimator::estimate(const cv::Mat& gray8, EstimateOverlay* overlay) {
  const auto& opt = config_.options;
  if (gray8.empty()) return fail(VisionErrc::BadFormat, "empty frame");
  if (gray8.type() != CV_8UC1)
    return fail(VisionErrc::BadFormat, "frame is not 8-bit single-channel (convert with toGray8)");
  if (gray8.cols < opt.minSidePx || gray8.rows < opt.minSidePx)
    return fail(VisionErrc::TooSmall, "frame " + std::to_string(gray8.cols) + "x" + std::to_string(gray8.rows) +
                                          " is smaller than " + std::to_string(opt.minSidePx) + " px per side");
  if (static_cast<long long>(gray8.cols) * gray8.rows > opt.maxPixels)
    return fail(VisionErrc::TooLarge, "frame has more than " + std::to_string(opt.maxPixels) + " pixels");
  if (overlay) overlay->clear();
  const cv::Mat& img = gray8;
  const CheckerLevels lv = levels(img);
  if (lv.dark >= 245) return fail(VisionErrc::Saturated, "frame is saturated");
  if (lv.lit - lv.dark < std::max(15.0, 8.0 * lv.noise))
    return fail(VisionErrc::NoTarget,
                "no checker: lit and dark areas differ by " + std::to_string(lv.lit - lv.dark) + " DN");

  // Texture suppression: a box of one LCD pixel (in image px) averages the black matrix and the
  // stripe pattern away, and being symmetric it leaves the equivalent step of each edge in place.
  const double s0 = config_.camera.umPerPx();
  const int k = std::max(
      1, 2 * static_cast<int>(std::lround(0.5 * (std::min(config_.lcd.pitchHUm, config_.lcd.pitchVUm) / s0 - 1))) + 1);
  cv::boxFilter(img, gradV_, CV_32F, cv::Size(k, k), cv::Point(-1, -1), true, cv::BORDER_REPLICATE);
  const cv::Mat& smooth = gradV_;
  const double mid = 0.5 * (lv.dark + lv.lit);

  // Coarse edges: crossings of the mid level on a grid of rows and columns.
  points_.clear();
  const int margin = k;
  const int rowStep = std::max(2, img.rows / 160), colStep = std::max(2, img.cols / 160);
  for (int v = margin; v < img.rows - margin; v += rowStep)
    scanCrossings(smooth.ptr<float>(v), 1, img.cols, margin, mid, v, true, points_);
  for (int u = margin; u < img.cols - margin; u += colStep)
    scanCrossings(smooth.ptr<float>(0) + u, static_cast<std::ptrdiff_t>(smooth.step[0] / sizeof(float)), img.rows,
                  margin, mid, u, false, points_);
  auto coarse = findPerpendicularLines(points_, 2.5, 12, 0.2 * std::min(img.cols, img.rows));
  if (!coarse.ok()) return fail(coarse.error().code, coarse.error().message);
  Eigen::Vector2d x0 = coarse->intersection();
  if (!insideImage(x0, img.cols, img.rows))
    return fail(VisionErrc::IntersectionOutside, "the edges intersect outside the image");
  double theta = std::atan2(coarse->a.direction.y(), coarse->a.direction.x());

  PoseEstimate pe;
  pe.invMagnification = config_.camera.invMagnification;
  if (!opt.dissertationMethod) {
    const Result<Eigen::Vector2d> r = refineEdges(config_, img, smooth, lv.lit - lv.dark, x0, theta, pe, overlay);
    if (!r.ok()) return fail(r.error().code, r.error().message);
    x0 = *r;
  } else {
    // Dissertation: Prewitt gradient, valid edges (Fig 4.21), Gaussian log-fit (appendix C).
    img.convertTo(gradU_, CV_32F);
    cv::Mat gu, gv;
    const cv::Mat kx = (cv::Mat_<float>(3, 3) << -1, 0, 1, -1, 0, 1, -1, 0, 1);
    cv::filter2D(gradU_, gu, CV_32F, kx, cv::Point(-1, -1), 0, cv::BORDER_REPLICATE);
    cv::filter2D(gradU_, gv, CV_32F, kx.t(), cv::Point(-1, -1), 0, cv::BORDER_REPLICATE);
    gu = cv::abs(gu);
    gv = cv::abs(gv);
    double gmax = 0;
    cv::minMaxLoc(gu, nullptr, &gmax);
    double gmaxV = 0;
    cv::minMaxLoc(gv, nullptr, &gmaxV);
    const double low = opt.noiseThresholdDn >= 0 ? opt.noiseThresholdDn : std::max(4.0, 6.0 * 3.0 * lv.noise);
    const double excl = 3.0 * k;
    std::vector<Eigen::Vector2d> ds1, ds2;
    std::vector<double> xs, ys;
    auto classify = [&](const Eigen::Vector2d& p) {
      if ((p - x0).norm() < excl) return;
      const double da = std::abs(coarse->a.distance(p)), db = std::abs(coarse->b.distance(p));
      if (da < 3.0 && da < db)
        ds1.push_back(p);
      else if (db < 3.0)
        ds2.push_back(p);
    };
    // One valid edge per row/column: the run above the low threshold holding the largest peak.
    auto scan = [&](const float* g, std::ptrdiff_t stride, int len, int fixed, bool alongU, double gm) {
      int bestS = -1, bestE = -1;
      double bestPeak = 0.5 * gm;
      int i = 1;
      while (i < len - 1) {
        if (g[i * stride] <= low) {
          ++i;
          continue;
        }
        const int s = i;
        double peak = 0;
        while (i < len - 1 && g[i * stride] > low) peak = std::max<double>(peak, g[i++ * stride]);
        if (i >= len - 1) break;
        if (peak > bestPeak) {
          bestPeak = peak;
          bestS = s;
          bestE = i;
        }
      }
      if (bestS < 0 || bestE - bestS < 3) return;
      xs.clear();
      ys.clear();
      for (int j = bestS; j < bestE; ++j) {
        xs.push_back(j);
        ys.push_back(g[j * stride]);
      }
      auto gf = fitGaussianLog(xs, ys);
      if (!gf.ok() || gf->mean < bestS - 1 || gf->mean > bestE) return;
      classify(alongU ? Eigen::Vector2d(gf->mean, fixed) : Eigen::Vector2d(fixed, gf->mean));
    };
    for (int v = 1; v < img.rows - 1; ++v) scan(gu.ptr<float>(v), 1, img.cols, v, true, gmax);
    for (int u = 1; u < img.cols - 1; ++u)
      scan(gv.ptr<float>(0) + u, static_cast<std::ptrdiff_t>(gv.step[0] / sizeof(float)), img.rows, u, false, gmaxV);
    if (ds1.size() < 6 || ds2.size() < 6) return fail(VisionErrc::OneLine, "too few valid edges on one of the lines");
    const DissertationLines dl = fitDissertationLines(ds1, ds2, theta, x0, opt.maxNewtonIterations, opt.newtonEpsilon);
    if (!dl.valid) return fail(VisionErrc::FitFailed, "edge fit is degenerate");
    x0 = dl.intersection;
    theta = dl.thetaA;
    pe.quality.pointsLine1 = static_cast<int>(ds1.size());
    pe.quality.pointsLine2 = static_cast<int>(ds2.size());
    pe.quality.residualRmsPx = dl.rmsPx;
    pe.quality.newtonIterations = dl.iterations;
    pe.quality.converged = dl.converged;
    pe.covPx = pointLinesCovariance(ds1, ds2, x0, theta);
    if (overlay) {
      const Eigen::Vector2d tA(std::cos(theta), std::sin(theta)), tB(-tA.y(), tA.x());
      overlay->line1 = {x0, tA};
      overlay->line2 = {x0, tB};
      overlay->points1 = ds1;
      overlay->points2 = ds2;
    }
  }
  if (!insideImage(x0, img.cols, img.rows))
    return fail(VisionErrc::IntersectionOutside, "the edges intersect outside the image");
  if (overlay) overlay->intersection = x0;
  pe.xPx = x0.x();
  pe.yPx = x0.y();
  pe.thetaRad = wrapPeriod(theta, kPi / 2);
  pe.thetaAbsolute = false;
  pe.lcdPitchVUm = config_.lcd.pitchVUm;
  const double s = config_.camera.pixelUm * pe.invMagnification;
  const Eigen::Vector2d rel = rotation(-pe.thetaRad) * (x0 - config_.camera.principalPoint()) * s;
  pe.xUm = rel.x();
  pe.yUm = rel.y();
  setPoseSigmas(pe, config_.camera.principalPoint(), s);
  pe.quality.contrastDn = lv.lit - lv.dark;
  pe.quality.noiseDn = lv.noise;
  return pe;
}

}  // namespace mtp
