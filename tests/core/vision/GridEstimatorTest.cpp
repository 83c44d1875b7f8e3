// The dense grid target's estimator (issue 18 item 5): 6σ at one pose in the series noise model
// against the goal and the Cramér-Rao bound of the grid's own expected image, held-out poses from a
// named seed (any θ, M⁻¹ ± 10 %, blur 0.5–1.8 px, random stripe weights) without a period slip, and
// bad frames refused with their codes. MTP_GRID_N (default 24) sets the held-out set's size,
// MTP_GRID_SEED its seed, MTP_GRID_VERBOSE=1 prints every frame.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <numbers>
#include <random>

#include "CrosshairBound.h"
#include "mtp/geometry/Pose2.h"
#include "mtp/optics/SyntheticCamera.h"
#include "mtp/vision/GridEstimator.h"
#include "mtp/vision/PoseEstimator.h"
#include "mtp/vision/VisionErrc.h"

namespace mtp {
namespace {

int envInt(const char* name, int fallback) {
  const char* e = std::getenv(name);
  return e ? std::atoi(e) : fallback;
}

TargetLayout gridLayout(TargetPolarity polarity = TargetPolarity::WhiteOnBlack) {
  TargetLayout l;
  l.pattern = TargetPattern::Grid;
  l.polarity = polarity;
  return l;
}

EstimatorConfig gridConfig(TargetPolarity polarity = TargetPolarity::WhiteOnBlack) {
  EstimatorConfig cfg;
  cfg.layout = gridLayout(polarity);
  cfg.options.method = EstimatorMethod::Grid;
  return cfg;
}

/// Error of an estimate along the LCD axes, px, and of θ (rad).
struct GridError {
  double x = 0, y = 0, theta = 0;
};
GridError errorOf(const PoseEstimate& e, const RenderedFrame& f) {
  const Eigen::Vector2d d = rotation(-f.thetaRad) * Eigen::Vector2d(e.xPx - f.xPx, e.yPx - f.yPx);
  return {d.x(), d.y(), wrapPi(e.thetaRad - f.thetaRad)};
}

// One pose in the series conditions (σ 0.8 px before the pixel integration, gain 420, read noise
// 2.5 DN, shot 0.25 DN/DN, vignetting, PRNU, mura): 100 frames of the renderer's noise model.
TEST(GridEstimator, SixSigmaAtOnePoseMeetsTheGoalAndTracksTheBound) {
  RenderSettings rs = seriesConditions();
  rs.keepExpected = true;
  const TargetPlacement placement{1921, 512};
  const double theta = 0.0031, du = 0.37, dv = -0.21;
  SyntheticCamera camera(CameraModel{}, rs);
  TargetShot shot;
  shot.layout = gridLayout();
  shot.placement = placement;
  shot.thetaRad = theta;
  shot.offsetUPx = du;
  shot.offsetVPx = dv;
  auto f0 = camera.renderShot(LcdGeometry{}, shot, 1);
  ASSERT_TRUE(f0.ok()) << f0.error().message;
  GridEstimator est(gridConfig());
  const double s = CameraModel{}.umPerPx();
  double sx = 0, sy = 0, st = 0, mx = 0, my = 0, mt = 0, zx = 0, zy = 0, zt = 0;
  const int n = 100;
  for (int i = 0; i < n; ++i) {
    const cv::Mat frame = noisyFrame(f0->expectedDn, rs, 1000 + i);
    auto r = est.estimate(frame);
    ASSERT_TRUE(r.ok()) << "frame " << i << ": " << r.error().text();
    const GridError e = errorOf(*r, *f0);
    mx += e.x, my += e.y, mt += e.theta;
    sx += e.x * e.x, sy += e.y * e.y, st += e.theta * e.theta;
    zx += std::pow(e.x * s / r->sigmaXUm, 2), zy += std::pow(e.y * s / r->sigmaYUm, 2);
    zt += std::pow(e.theta / r->sigmaThetaRad, 2);
  }
  mx /= n, my /= n, mt /= n;
  const double sdx = std::sqrt(sx / n - mx * mx), sdy = std::sqrt(sy / n - my * my), sdt = std::sqrt(st / n - mt * mt);
  const SixSigma bound = sixSigmaBound(theta, seriesConditions(), placement, du, dv, PixelLikelihood::QuantizedClipped,
                                       1, true, gridLayout());
  std::cout << "grid, 100 frames: 6σ X " << 6 * sdx * s << " Y " << 6 * sdy * s << " µm, θ " << 6 * sdt << " rad; bias "
            << mx << " / " << my << " px; bound 6σ X " << bound.x << " Y " << bound.y << " µm, θ " << bound.theta
            << " rad; rms z " << std::sqrt(zx / n) << " / " << std::sqrt(zy / n) << " / " << std::sqrt(zt / n) << "\n";
  // Issue 18's goals: 6σ ≤ 0.06 µm in X and Y, θ ≤ 1e-5 rad. Y and θ meet them. X cannot with
  // this pattern: its own bound is above 0.06 µm (one stripe in nine lights the X lines; the rows'
  // R/G/B harmonics n ≡ 0 mod 3 carry X but also the unknown stripe weights and are left out).
  EXPECT_LE(6 * sdy * s, 0.06);
  EXPECT_LE(6 * sdt, 1e-5);
  EXPECT_GT(bound.x, 0.06) << "the bound now allows the X goal: assert it";
  EXPECT_LE(std::abs(mx), 0.002);
  EXPECT_LE(std::abs(my), 0.002);
  // No estimator beats the bound; the grid's is within 1.12× of it in X, 1.05× in Y.
  EXPECT_GE(6 * sdx * s, 0.95 * bound.x);
  EXPECT_LE(6 * sdx * s, 1.12 * bound.x);
  EXPECT_GE(6 * sdy * s, 0.95 * bound.y);
  EXPECT_LE(6 * sdy * s, 1.05 * bound.y);
  EXPECT_LE(6 * sdt, 1.35 * bound.theta);
  // The reported σ describes the scatter (issue 18 item 4: rms z-score within [0.8, 1.25]).
  for (double z : {zx, zy, zt}) {
    EXPECT_GT(std::sqrt(z / n), 0.8);
    EXPECT_LT(std::sqrt(z / n), 1.25);
  }
}

/// Held-out grid draw `index` of the set named `seed` (same pair → same frame).
struct GridDraw {
  RenderedFrame frame;
  double invMagnification = 0, blurPx = 0;
  TargetPolarity polarity = TargetPolarity::WhiteOnBlack;
  bool ok = false;
};
GridDraw drawHeldOutGrid(std::uint64_t seed, int index) {
  std::mt19937_64 rng(seed * 7919 + static_cast<std::uint64_t>(index));
  std::uniform_real_distribution<double> u01(0, 1);
  auto uni = [&](double lo, double hi) { return lo + (hi - lo) * u01(rng); };
  GridDraw d;
  CameraModel cam;
  cam.invMagnification *= uni(0.9, 1.1);
  d.invMagnification = cam.invMagnification;
  RenderSettings rs;
  rs.supersample = 4;
  rs.blurGrid = 4;
  rs.psfSigmaPx = d.blurPx = uni(0.5, 1.8);
  rs.readNoiseDn = uni(2, 4);
  for (double& w : rs.stripeWeights) w = uni(0.4, 1.0);
  rs.prnuSeed = rng() % 100000 + 1;
  rs.muraSeed = rng() % 100000 + 1;
  TargetShot shot;
  d.polarity = u01(rng) < 0.25 ? TargetPolarity::BlackOnWhite : TargetPolarity::WhiteOnBlack;
  rs.gainDn = d.polarity == TargetPolarity::BlackOnWhite ? uni(180, 240) : uni(200, 420);
  shot.layout = gridLayout(d.polarity);
  shot.placement = {static_cast<int>(900 + rng() % 1800), static_cast<int>(300 + rng() % 400)};
  shot.thetaRad = uni(-std::numbers::pi, std::numbers::pi);
  shot.offsetUPx = uni(-100, 100);
  shot.offsetVPx = uni(-70, 70);
  SyntheticCamera camera(cam, rs);
  auto f = camera.renderShot(LcdGeometry{}, shot, rng());
  EXPECT_TRUE(f.ok()) << (f.ok() ? "" : f.error().message);
  if (f.ok()) d.frame = std::move(*f), d.ok = true;
  return d;
}

TEST(GridEstimator, HeldOutPosesStayOnTheReferenceWithoutAPeriodSlip) {
  const int n = std::max(8, envInt("MTP_GRID_N", 24));
  const auto seed = static_cast<std::uint64_t>(envInt("MTP_GRID_SEED", 1805));
  const bool verbose = envInt("MTP_GRID_VERBOSE", 0) != 0;
  double se = 0, maxE = 0, st = 0, maxT = 0;
  int ok = 0;
  for (int i = 0; i < n; ++i) {
    const GridDraw d = drawHeldOutGrid(seed, i);
    ASSERT_TRUE(d.ok);
    auto r = GridEstimator(gridConfig(d.polarity)).estimate(d.frame.gray);
    ASSERT_TRUE(r.ok()) << "frame " << i << ": " << r.error().text();
    const GridError e = errorOf(*r, d.frame);
    const double err = std::hypot(e.x, e.y);
    if (verbose)
      std::cout << "frame " << i << " θ " << d.frame.thetaRad << " M^-1 " << d.invMagnification << " blur " << d.blurPx
                << (d.polarity == TargetPolarity::BlackOnWhite ? " bow" : "")
                << " at 255: " << cv::countNonZero(d.frame.gray == 255) << " px, σ " << std::sqrt(r->covPx(0, 0))
                << " px: err X " << e.x << " Y " << e.y << " px, θ " << e.theta << " rad\n";
    EXPECT_LT(err, 0.01) << "frame " << i << " is " << err << " px off (a period is ≈ 20 px)";
    EXPECT_LT(std::abs(e.theta), 1e-4) << "frame " << i;
    EXPECT_NEAR(r->invMagnification / d.invMagnification, 1.0, 1e-4) << "frame " << i;
    se += err * err, st += e.theta * e.theta;
    maxE = std::max(maxE, err), maxT = std::max(maxT, std::abs(e.theta));
    ++ok;
  }
  const double rms = std::sqrt(se / ok);
  std::cout << "held-out grids (seed " << seed << "): " << ok << " frames, rms " << rms << " px, max " << maxE
            << " px, θ rms " << std::sqrt(st / ok) << " max " << maxT << " rad\n";
  EXPECT_LE(rms, 0.002);
}

RenderSettings dimmer() {
  RenderSettings rs;
  rs.gainDn = 250;
  return rs;
}

cv::Mat renderGrid(const TargetShot& shot, RenderSettings rs = dimmer()) {
  SyntheticCamera camera(CameraModel{}, rs);
  auto f = camera.renderShot(LcdGeometry{}, shot, 7);
  EXPECT_TRUE(f.ok());
  return f.ok() ? f->gray : cv::Mat();
}

TEST(GridEstimator, BadFramesAreRefusedWithTheirCodes) {
  GridEstimator est(gridConfig());
  TargetShot shot;
  shot.layout = gridLayout();
  shot.placement = {1921, 512};
  shot.thetaRad = 0.2;

  const cv::Mat blank(480, 640, CV_8U, cv::Scalar(6));
  auto r = est.estimate(blank);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, VisionErrc::NoTarget) << r.error().text();

  RenderSettings bright;
  bright.gainDn = 4000;
  r = est.estimate(renderGrid(shot, bright));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, VisionErrc::Saturated) << r.error().text();

  TargetShot far = shot;  // the locator off the frame: the lattice alone cannot tell the period
  far.offsetUPx = 500;
  r = est.estimate(renderGrid(far));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, VisionErrc::AmbiguousPeriod) << r.error().text();

  TargetShot cross = shot;  // the cross-hairs are no lattice
  cross.layout = TargetLayout{};
  r = est.estimate(renderGrid(cross));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, VisionErrc::NoTarget) << r.error().text();

  TargetShot other = shot;  // a grid of a 30 % larger period than the setup's
  CameraModel wide;
  wide.invMagnification *= 1.3;
  SyntheticCamera wideCam(wide, dimmer());
  auto wf = wideCam.renderShot(LcdGeometry{}, other, 3);
  ASSERT_TRUE(wf.ok());
  r = est.estimate(wf->gray);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, VisionErrc::NoTarget) << r.error().text();

  EstimatorConfig crossCfg = gridConfig();
  crossCfg.layout.pattern = TargetPattern::Crosshair;
  r = GridEstimator(crossCfg).estimate(renderGrid(shot));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, VisionErrc::BadLayout);

  r = est.estimate(cv::Mat(40, 40, CV_8U, cv::Scalar(0)));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, VisionErrc::TooSmall);

  // Through the front door: the method dispatches to the grid.
  auto pe = PoseEstimator(gridConfig()).estimate(renderGrid(shot));
  ASSERT_TRUE(pe.ok()) << pe.error().text();
  EXPECT_TRUE(pe->thetaAbsolute);
  EXPECT_NEAR(pe->thetaRad, 0.2, 1e-4);
}

}  // namespace
}  // namespace mtp
