#pragma once
// The cross-hairs estimators' accuracy references shared by their tests: the reference renderer's
// static conditions and the Cramér-Rao bound of a shot's position from its expected image.
#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

#include <opencv2/core.hpp>

#include "mtp/optics/SyntheticCamera.h"

namespace mtp {

// The reference renderer's static conditions (../shared/data/estimation/series: gain 420 DN, read
// noise 2.5 DN, σ 0.8 px applied before the pixel integration, vignetting 0.15, PRNU 0.008, mura 0.03).
inline RenderSettings seriesConditions() {
  RenderSettings rs;
  rs.supersample = 5;
  rs.blurGrid = 5;
  rs.gainDn = 420;
  rs.readNoiseDn = 2.5;
  rs.vignetting = 0.15;
  rs.prnu = 0.008;
  rs.lcdMura = 0.03;
  return rs;
}

struct SixSigma {
  double x = 0, y = 0;  ///< LCD µm, from every usable pixel
  double xStripe = 0;   ///< LCD µm, X from the pixels across the lit stripe alone
  double yRow = 0;      ///< LCD µm, Y from the pixels across the lit row alone
  double theta = 0;     ///< rad, from every usable pixel
};

// Frame `seed` of the renderer's noise model on its expected level E (RenderedFrame::expectedDn,
// black included): round(E + n·√(σ_read² + κ·(E − black))), n standard normal, clipped to 0…255.
// The same frame as SyntheticCamera::render with that seed (same generator and model), many
// frames of one pose at the cost of one render.
inline cv::Mat noisyFrame(const cv::Mat& expectedDn, const RenderSettings& rs, std::uint64_t seed) {
  cv::Mat n(expectedDn.size(), CV_32F), out(expectedDn.size(), CV_8U);
  cv::RNG rng(seed);
  rng.fill(n, cv::RNG::NORMAL, 0.0, 1.0);
  const float black = static_cast<float>(rs.blackDn), rn2 = static_cast<float>(rs.readNoiseDn * rs.readNoiseDn),
              shot = static_cast<float>(rs.shotDnPerE);
  for (int r = 0; r < out.rows; ++r) {
    const float* e = expectedDn.ptr<float>(r);
    const float* z = n.ptr<float>(r);
    std::uint8_t* o = out.ptr<std::uint8_t>(r);
    for (int c = 0; c < out.cols; ++c) {
      const float dn = e[c] + z[c] * std::sqrt(rn2 + shot * std::max(0.0f, e[c] - black));
      o[c] = static_cast<std::uint8_t>(std::clamp(std::nearbyint(dn), 0.0f, 255.0f));
    }
  }
  return out;
}

// Fisher information J(E) (1/DN²) of one pixel's reading about its expected level E, for the
// reading the renderer makes: q = round(E + n·s) clipped to 0…255, s² = σ_read² + κ·(E − black).
// Level k has p_k = Φ(b_k) − Φ(a_k), a_k = (k − ½ − E)/s, b_k = (k + ½ − E)/s (a_0 = −∞, b_255 = +∞),
// and J = Σ_k (dp_k/dE)² / p_k with dp_k/dE = −φ(b)·(1 + b·s')/s + φ(a)·(1 + a·s')/s, s' = κ/(2s).
// Unclipped and fine-grained it is 1/s² + s'²·2/s² (the level's and the spread's information); a
// pixel far above 255 gives none, one a few s above still some (P(q = 255) moves with E).
class PixelInformation {
 public:
  PixelInformation(double readNoiseDn, double shotDnPerE, double blackDn) {
    const auto phi = [](double x) { return std::exp(-0.5 * x * x) / std::sqrt(2 * std::numbers::pi); };
    const auto cdf = [](double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); };
    table_.resize(kNodes);
    for (int i = 0; i < kNodes; ++i) {
      const double e = kLo + i * kStep;
      const double s = std::sqrt(readNoiseDn * readNoiseDn + shotDnPerE * std::max(0.0, e - blackDn));
      const double ds = e > blackDn ? shotDnPerE / (2 * s) : 0.0;
      const int k0 = std::max(0, static_cast<int>(std::floor(e - 12 * s))),
                k1 = std::min(255, static_cast<int>(std::ceil(e + 12 * s)));
      double j = 0;
      for (int k = k0; k <= k1; ++k) {
        const double a = (k - 0.5 - e) / s, b = (k + 0.5 - e) / s;
        const double pa = k == 0 ? 0.0 : cdf(a), pb = k == 255 ? 1.0 : cdf(b);
        const double da = k == 0 ? 0.0 : phi(a) * (1 + a * ds) / s, db = k == 255 ? 0.0 : phi(b) * (1 + b * ds) / s;
        const double p = pb - pa, dp = da - db;
        if (p > 1e-300) j += dp * dp / p;
      }
      table_[i] = j;
    }
  }
  double operator()(double e) const {
    const double x = std::clamp((e - kLo) / kStep, 0.0, kNodes - 1.001);
    const int i = static_cast<int>(x);
    return table_[i] + (x - i) * (table_[i + 1] - table_[i]);
  }

 private:
  static constexpr double kLo = -20, kStep = 0.05;
  static constexpr int kNodes = 9000;  // E up to 430 DN
  std::vector<double> table_;
};

/// Which likelihood the bound takes for a pixel's reading.
enum class PixelLikelihood {
  Gaussian,          ///< unquantized Gaussian, v = σ_read² + κ·(E − black), pixels with E < 250 only
  QuantizedClipped,  ///< the renderer's own: rounded and clipped to 0…255 (PixelInformation), every pixel
};

// Cramér-Rao bound (6σ, LCD µm) of a shot's X and Y from its expected (noiseless) image: Fisher
// information Σ J(E)·∇E ∇Eᵀ over the pixels not within 5 px of the intersection, J = 1/v for the
// Gaussian likelihood (v = σ_read² + κ·(E − black), pixels E < 250 DN) or PixelInformation for the
// quantized clipped one (the default: the renderer's own); ∇ by central differences of the
// renderer's area-integrated expected image (±0.02 px, ±2e-5 rad: a 4× smaller step changes the
// bound by < 0.1 %) in (u, v, θ) and in the nuisance parameters no estimator is given: M⁻¹,
// the three stripe weights, the blur σ and the black level (bound = √ of the Schur complement's
// inverse). They cost X about 1 %: the row's R/G/B pattern carries X in its second harmonic
// against its first whatever the weights. (du, dv): the shot's offset from the principal point, px;
// magFactor: M⁻¹ over the nominal. X and Y along the LCD axes at any θ; xStripe / yRow assume θ ≈ 0.
// layout: the target drawn (default the cross-hairs; the machinery is pattern-agnostic, e.g. the grid).
inline SixSigma sixSigmaBound(double theta, const RenderSettings& base, TargetPlacement placement, double du = 0,
                              double dv = 0, PixelLikelihood likelihood = PixelLikelihood::QuantizedClipped,
                              double magFactor = 1, bool withDots = true, const TargetLayout& layout = {}) {
  auto expected = [&](double t, double u, double v, RenderSettings rs, double dm = 1) {
    rs.keepExpected = true;
    CameraModel cam;
    cam.invMagnification *= magFactor * dm;
    SyntheticCamera camera(cam, rs);
    TargetShot shot;
    shot.layout = layout;
    shot.placement = placement;
    if (!withDots) shot.layout.referenceElements.clear();
    shot.thetaRad = t;
    shot.offsetUPx = du + u;
    shot.offsetVPx = dv + v;
    return *camera.renderShot(LcdGeometry{}, shot, 1);
  };
  const auto diff = [&](auto&& vary, double h) {
    RenderSettings a = base, b = base;
    vary(a, h);
    vary(b, -h);
    return cv::Mat((expected(theta, 0, 0, a).expectedDn - expected(theta, 0, 0, b).expectedDn) / (2 * h));
  };
  const RenderedFrame f0 = expected(theta, 0, 0, base);
  const double h = 0.02, ht = 2e-5, hm = 1e-3;
  std::vector<cv::Mat> g = {
      (expected(theta, h, 0, base).expectedDn - expected(theta, -h, 0, base).expectedDn) / (2 * h),
      (expected(theta, 0, h, base).expectedDn - expected(theta, 0, -h, base).expectedDn) / (2 * h),
      (expected(theta + ht, 0, 0, base).expectedDn - expected(theta - ht, 0, 0, base).expectedDn) / (2 * ht),
      (expected(theta, 0, 0, base, 1 + hm).expectedDn - expected(theta, 0, 0, base, 1 - hm).expectedDn) / (2 * hm)};
  for (int k = 0; k < 3; ++k) g.push_back(diff([k](RenderSettings& r, double d) { r.stripeWeights[k] += d; }, 0.01));
  g.push_back(diff([](RenderSettings& r, double d) { r.psfSigmaPx += d; }, 0.01));
  g.push_back(diff([](RenderSettings& r, double d) { r.blackDn += d; }, 0.5));
  const int n = static_cast<int>(g.size());
  const Eigen::Vector2d t(std::cos(theta), std::sin(theta)), x0(f0.xPx, f0.yPx);
  Eigen::MatrixXd F = Eigen::MatrixXd::Zero(n, n);
  const PixelInformation info(base.readNoiseDn, base.shotDnPerE, base.blackDn);
  const bool clipped = likelihood == PixelLikelihood::QuantizedClipped;
  double fx = 0, fy = 0;
  for (int r = 0; r < f0.expectedDn.rows; ++r)
    for (int c = 0; c < f0.expectedDn.cols; ++c) {
      const double e = f0.expectedDn.at<float>(r, c);
      const Eigen::Vector2d p = Eigen::Vector2d(c, r) - x0;
      if (p.norm() < 5 || (!clipped && e >= 250)) continue;
      const double var = clipped
                             ? 1 / info(e)
                             : base.readNoiseDn * base.readNoiseDn + base.shotDnPerE * std::max(0.0, e - base.blackDn);
      Eigen::VectorXd gr(n);
      for (int k = 0; k < n; ++k) gr[k] = g[k].at<float>(r, c);
      F += gr * gr.transpose() / var;
      if (std::abs(p.dot(t)) <= 4.5) fx += gr[0] * gr[0] / var;                     // across the lit stripe
      if (std::abs(p.x() * t.y() - p.y() * t.x()) <= 7) fy += gr[1] * gr[1] / var;  // across the lit row
    }
  const Eigen::MatrixXd C = F.inverse();
  const double s = CameraModel{}.umPerPx() * magFactor;
  const Eigen::Matrix2d uv = C.topLeftCorner<2, 2>();
  const Eigen::Vector2d nrm(-t.y(), t.x());  // LCD X along t in the image, LCD Y along t rotated +90°
  return {6 * s * std::sqrt(t.dot(uv * t)), 6 * s * std::sqrt(nrm.dot(uv * nrm)), 6 * s / std::sqrt(fx),
          6 * s / std::sqrt(fy), 6 * std::sqrt(C(2, 2))};
}

}  // namespace mtp
