// The per-frame covariance (PoseEstimate::covPx) against the actual errors of held-out frames the
// SyntheticCamera renders from a named seed: random pose, θ, M⁻¹, blur, exposure, read noise and
// lit-stripe colour. Calibrated: the z-scores (error / reported σ) have a standard deviation near 1
// per axis; physical: σ grows with blur, with a dimmer exposure and on a blue stripe.
// MTP_UNCERTAINTY_N (default 120) sets the held-out set's size; the `slow` variant sweeps 600.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <numbers>
#include <random>
#include <vector>

#include "CheckerHeldOut.h"
#include "mtp/geometry/Pose2.h"
#include "mtp/optics/SyntheticCamera.h"
#include "mtp/vision/CheckerEstimator.h"
#include "mtp/vision/CrosshairEstimator.h"

namespace mtp {
namespace {

constexpr double kPi = std::numbers::pi;

/// One held-out case: what the camera saw and the estimator's config for it.
struct HeldOutCase {
  RenderedFrame frame;
  EstimatorConfig config;
};

/// Photometry of a held-out case. The PSF acts on the supersampled grid (blurGrid = supersample),
/// so the rendered truth carries no renderer bias at the 1e-3 px level the σ are.
struct CaseParams {
  double thetaRad = 0.01, du = 0, dv = 0, magFactor = 1;
  double blurPx = 0.8, gainDn = 400, readNoiseDn = 3;
  int stripe = 1;  ///< lit stripe colour of the vertical line: 0 red, 1 green, 2 blue
  TargetPattern pattern = TargetPattern::Crosshair;
};

HeldOutCase renderCase(const CaseParams& p, std::uint64_t seed) {
  CameraModel cam;
  cam.invMagnification *= p.magFactor;
  RenderSettings rs;
  rs.supersample = 4;
  rs.blurGrid = 4;
  rs.psfSigmaPx = p.blurPx;
  rs.gainDn = p.gainDn;
  rs.readNoiseDn = p.readNoiseDn;
  rs.prnuSeed = seed;
  rs.muraSeed = seed + 1;
  SyntheticCamera camera(cam, rs);
  TargetShot shot;
  shot.layout.pattern = p.pattern;
  shot.placement = {1920 + p.stripe, 512};
  shot.thetaRad = p.thetaRad;
  shot.offsetUPx = p.du;
  shot.offsetVPx = p.dv;
  auto f = camera.renderShot(LcdGeometry{}, shot, seed);
  EXPECT_TRUE(f.ok()) << (f.ok() ? "" : f.error().message);
  HeldOutCase c;
  if (f.ok()) c.frame = std::move(*f);
  c.config.layout.pattern = p.pattern;
  c.config.options.method = p.pattern == TargetPattern::Checker ? EstimatorMethod::Checker : EstimatorMethod::Crosshair;
  return c;
}

/// A held-out parameter draw from `rng`: any θ, M⁻¹ ±5 %, blur 0.5–1.8 px, exposure from dim to
/// clipped lines, read noise 2–5 DN, any stripe colour.
CaseParams drawCase(std::mt19937_64& rng, TargetPattern pattern) {
  std::uniform_real_distribution<double> th(-kPi, kPi), off(-1, 1), mag(0.95, 1.05), blur(0.5, 1.8), gain(150, 900),
      noise(2, 5);
  CaseParams p;
  p.pattern = pattern;
  p.thetaRad = th(rng);
  p.du = 120 * off(rng);
  p.dv = 80 * off(rng);
  p.magFactor = mag(rng);
  p.blurPx = blur(rng);
  p.gainDn = gain(rng);
  p.readNoiseDn = noise(rng);
  p.stripe = static_cast<int>(rng() % 3);
  return p;
}

double sampleSd(const std::vector<double>& v) {
  double m = 0, q = 0;
  for (double x : v) m += x;
  m /= static_cast<double>(v.size());
  for (double x : v) q += (x - m) * (x - m);
  return std::sqrt(q / static_cast<double>(v.size() - 1));
}

/// z-scores of x, y (image px) and θ over `n` held-out frames of `seed`.
struct ZScores {
  std::vector<double> x, y, theta;
};

ZScores heldOutZScores(TargetPattern pattern, std::uint64_t seed, int n) {
  std::mt19937_64 rng(seed);
  ZScores z;
  for (int i = 0; i < n; ++i) {
    const CaseParams p = drawCase(rng, pattern);
    const HeldOutCase c = renderCase(p, seed * 1000 + i);
    auto r = pattern == TargetPattern::Checker ? CheckerEstimator(c.config).estimate(c.frame.gray)
                                               : CrosshairEstimator(c.config).estimate(c.frame.gray);
    if (!r.ok()) {
      ADD_FAILURE() << "frame " << i << ": " << r.error().name() << " " << r.error().message;
      continue;
    }
    const double sx = std::sqrt(r->covPx(0, 0)), sy = std::sqrt(r->covPx(1, 1)), st = std::sqrt(r->covPx(2, 2));
    EXPECT_GT(sx, 0) << i;
    EXPECT_GT(st, 0) << i;
    if (!(sx > 0 && sy > 0 && st > 0)) continue;
    const double period = pattern == TargetPattern::Checker ? kPi / 2 : 2 * kPi;
    z.x.push_back((r->xPx - c.frame.xPx) / sx);
    z.y.push_back((r->yPx - c.frame.yPx) / sy);
    z.theta.push_back(wrapPeriod(r->thetaRad - c.frame.thetaRad, period) / st);
  }
  return z;
}

void expectCalibrated(const ZScores& z, const char* what) {
  const double sx = sampleSd(z.x), sy = sampleSd(z.y), st = sampleSd(z.theta);
  std::cout << what << ": z-score sd x " << sx << ", y " << sy << ", θ " << st << " (" << z.x.size() << " frames)\n";
  for (double s : {sx, sy, st}) {
    EXPECT_GE(s, 0.8) << what;
    EXPECT_LE(s, 1.25) << what;
  }
}

int heldOutSize(int fallback) {
  const char* e = std::getenv("MTP_UNCERTAINTY_N");
  return e ? std::max(10, std::atoi(e)) : fallback;
}

TEST(PoseUncertainty, CrosshairZScoresAreCalibratedOnHeldOutFrames) {
  expectCalibrated(heldOutZScores(TargetPattern::Crosshair, 1812, heldOutSize(120)), "cross-hairs");
}

/// z-scores of the checker over `n` held-out frames of the set `seed` (CheckerHeldOut.h: random
/// stripe weights, M⁻¹ ±10 %, dim to clipped, both polarities).
ZScores checkerZScores(std::uint64_t seed, int n) {
  ZScores z;
  for (int i = 0; i < n; ++i) {
    const testing::CheckerDraw d = testing::drawHeldOutChecker(seed, i);
    auto r = CheckerEstimator(testing::heldOutCheckerConfig(d.polarity)).estimate(d.frame.gray);
    if (!r.ok()) {
      ADD_FAILURE() << "frame " << i << ": " << r.error().name() << " " << r.error().message;
      continue;
    }
    const double sx = std::sqrt(r->covPx(0, 0)), sy = std::sqrt(r->covPx(1, 1)), st = std::sqrt(r->covPx(2, 2));
    EXPECT_TRUE(sx > 0 && sy > 0 && st > 0) << i;
    if (!(sx > 0 && sy > 0 && st > 0)) continue;
    z.x.push_back((r->xPx - d.frame.xPx) / sx);
    z.y.push_back((r->yPx - d.frame.yPx) / sy);
    z.theta.push_back(wrapPeriod(r->thetaRad - d.frame.thetaRad, kPi / 2) / st);
  }
  return z;
}

TEST(PoseUncertainty, CheckerZScoresAreCalibratedOnHeldOutFrames) {
  const char* seed = std::getenv("MTP_UNCERTAINTY_SEED");
  expectCalibrated(checkerZScores(seed ? std::strtoull(seed, nullptr, 10) : 1815, heldOutSize(200)), "checker");
}

/// Mean reported σ (x px, y px, θ rad) of `frames` noise draws of one pose.
Eigen::Vector3d meanSigma(const CaseParams& p, std::uint64_t seed, int frames = 6) {
  Eigen::Vector3d s = Eigen::Vector3d::Zero();
  for (int i = 0; i < frames; ++i) {
    const HeldOutCase c = renderCase(p, seed + i);
    auto r = CrosshairEstimator(c.config).estimate(c.frame.gray);
    EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().message);
    if (!r.ok()) continue;
    s += r->covPx.diagonal().cwiseSqrt();
  }
  return s / frames;
}

TEST(PoseUncertainty, SigmaRisesWithBlurDimnessAndABlueStripe) {
  // One pose near θ = 0 (image u ≈ LCD X: the lit stripe gives x, the lit row y), one change each.
  CaseParams base;
  base.thetaRad = 0.012;
  base.du = 17.3;
  base.dv = -9.1;
  const Eigen::Vector3d s0 = meanSigma(base, 500);
  CaseParams blurred = base, dim = base, blue = base;
  blurred.blurPx = 1.6;
  dim.gainDn = 150;
  blue.stripe = 2;
  const Eigen::Vector3d sBlur = meanSigma(blurred, 600), sDim = meanSigma(dim, 700), sBlue = meanSigma(blue, 800);
  std::cout << "σ x/y px, θ rad: base " << s0.transpose() << "; blur 1.6 " << sBlur.transpose() << "; gain 150 "
            << sDim.transpose() << "; blue " << sBlue.transpose() << "\n";
  // Blur flattens the edges: the narrow lit stripe (x) loses most, the 5.8 px wide lit row (y) less.
  EXPECT_GT(sBlur[0], 1.3 * s0[0]);
  EXPECT_GT(sBlur[1], 1.05 * s0[1]);
  EXPECT_GT(sBlur[2], 1.1 * s0[2]);
  for (int k = 0; k < 3; ++k) EXPECT_GT(sDim[k], 1.3 * s0[k]) << k;
  // Blue (weight 0.7 against green's 1.0): less light across the lit stripe, x only.
  EXPECT_GT(sBlue[0], 1.1 * s0[0]);
  EXPECT_NEAR(sBlue[1] / s0[1], 1.0, 0.1);
}

TEST(PoseUncertainty, CheckerReportsAPositiveCovariance) {
  std::mt19937_64 rng(77);
  for (int i = 0; i < 3; ++i) {
    const HeldOutCase c = renderCase(drawCase(rng, TargetPattern::Checker), 7700 + i);
    auto r = CheckerEstimator(c.config).estimate(c.frame.gray);
    ASSERT_TRUE(r.ok()) << r.error().message;
    EXPECT_GT(r->covPx.determinant(), 0) << i;
    EXPECT_GT(r->sigmaXUm, 0);
    EXPECT_GT(r->sigmaYUm, 0);
  }
}

}  // namespace
}  // namespace mtp
