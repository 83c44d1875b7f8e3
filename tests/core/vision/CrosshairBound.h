#pragma once
// The cross-hairs estimators' accuracy references shared by their tests: the reference renderer's
// static conditions and the Cramér-Rao bound of a shot's position from its expected image.
#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstdint>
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

// Cramér-Rao bound (6σ, LCD µm) of a shot's X and Y from its expected (noiseless) image: Fisher
// information Σ ∇E ∇Eᵀ / v over the pixels an estimator can use (E < 250 DN, not within 5 px of the
// intersection), v = σ_read² + κ·(E − black), ∇ by central differences in (u, v, θ) and in the
// nuisance parameters no estimator is given: M⁻¹, the three stripe weights, the blur σ and the
// black level (bound = √ of the Schur complement's inverse). They cost X about 1 %: the row's R/G/B
// pattern carries X in its second harmonic against its first whatever the weights. (du, dv): the
// shot's offset from the principal point, px.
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

inline SixSigma sixSigmaBound(double theta, const RenderSettings& base, TargetPlacement placement, double du = 0,
                              double dv = 0) {
  auto expected = [&](double t, double u, double v, RenderSettings rs, double magFactor = 1) {
    rs.keepExpected = true;
    CameraModel cam;
    cam.invMagnification *= magFactor;
    SyntheticCamera camera(cam, rs);
    TargetShot shot;
    shot.placement = placement;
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
  double fx = 0, fy = 0;
  for (int r = 0; r < f0.expectedDn.rows; ++r)
    for (int c = 0; c < f0.expectedDn.cols; ++c) {
      const double e = f0.expectedDn.at<float>(r, c);
      const Eigen::Vector2d p = Eigen::Vector2d(c, r) - x0;
      if (e >= 250 || p.norm() < 5) continue;
      const double var = base.readNoiseDn * base.readNoiseDn + base.shotDnPerE * std::max(0.0, e - base.blackDn);
      Eigen::VectorXd gr(n);
      for (int k = 0; k < n; ++k) gr[k] = g[k].at<float>(r, c);
      F += gr * gr.transpose() / var;
      if (std::abs(p.dot(t)) <= 4.5) fx += gr[0] * gr[0] / var;                     // across the lit stripe
      if (std::abs(p.x() * t.y() - p.y() * t.x()) <= 7) fy += gr[1] * gr[1] / var;  // across the lit row
    }
  const Eigen::MatrixXd C = F.inverse();
  const double s = CameraModel{}.umPerPx();  // θ ≈ 0: image u, v are LCD X, Y
  return {6 * s * std::sqrt(C(0, 0)), 6 * s * std::sqrt(C(1, 1)), 6 * s / std::sqrt(fx), 6 * s / std::sqrt(fy),
          6 * std::sqrt(C(2, 2))};
}

}  // namespace mtp
