// Method 1 over the target's sub-pixel phase. The servo drives the target to the principal point
// ((W − 1)/2, (H − 1)/2): the vertical line centred on a pixel boundary at θ = 0, where every image
// row samples the line's profile at the same phases and a hard band edge flips with the noise.
#include "CrosshairBound.h"
#include "mtp/vision/CrosshairEstimator.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <vector>

#include "mtp/geometry/Pose2.h"

namespace mtp {
namespace {

// One pose of the sweep: the estimate's bias and spread over its frames, and its bound.
struct PhaseFigures {
  double theta = 0, offset = 0;
  double biasX = 0, biasY = 0;       ///< mean error, px along LCD X / Y
  double sdX = 0, sdY = 0, sdT = 0;  ///< standard deviations: px, px, rad
  SixSigma bound;                    ///< at this pose, or the nearest pose that has one
};

// Every k/steps px of one pixel.
std::vector<double> phaseSteps(int steps) {
  std::vector<double> out;
  for (int k = 0; k < steps; ++k) out.push_back(static_cast<double>(k) / steps);
  return out;
}

// Poses θ × offsets u = v (px) from the principal point (stripe 301, row 100: lit stripe
// green), in the series conditions; `frames` noisy frames of each (noisyFrame on one render).
// The bound is computed where boundAt(θ index, k) says so and otherwise taken from the previous
// pose that has one (it costs 12 renders).
template <typename BoundAt>
std::vector<PhaseFigures> sweepPhases(const EstimatorConfig& cfg, const std::vector<double>& thetas,
                                      const std::vector<double>& offsets, int frames, BoundAt&& boundAt) {
  const RenderSettings rs = seriesConditions();
  RenderSettings rsE = rs;
  rsE.keepExpected = true;
  SyntheticCamera camera(CameraModel{}, rsE);
  const TargetPlacement placement{301, 100};
  CrosshairEstimator est(cfg);
  std::vector<PhaseFigures> out;
  for (std::size_t it = 0; it < thetas.size(); ++it) {
    SixSigma bound;
    for (int k = 0; k < static_cast<int>(offsets.size()); ++k) {
      PhaseFigures p;
      p.theta = thetas[it];
      p.offset = offsets[k];
      TargetShot shot;
      shot.placement = placement;
      shot.thetaRad = p.theta;
      shot.offsetUPx = shot.offsetVPx = p.offset;
      const auto f = camera.renderShot(LcdGeometry{}, shot, 1);
      EXPECT_TRUE(f.ok());
      if (!f.ok()) return out;
      double sx = 0, sy = 0, st = 0, qx = 0, qy = 0, qt = 0;
      for (int i = 0; i < frames; ++i) {
        const auto r = est.estimate(noisyFrame(f->expectedDn, rs, 90000 + 1000 * it + 50 * k + i));
        EXPECT_TRUE(r.ok()) << "θ " << p.theta << " offset " << p.offset << " frame " << i;
        if (!r.ok()) continue;
        const Eigen::Vector2d e = rotation(-f->thetaRad) * Eigen::Vector2d(r->xPx - f->xPx, r->yPx - f->yPx);
        const double t = wrapPeriod(r->thetaRad - f->thetaRad, std::numbers::pi / 2);
        sx += e.x();
        sy += e.y();
        st += t;
        qx += e.x() * e.x();
        qy += e.y() * e.y();
        qt += t * t;
      }
      const auto sd = [&](double s, double q) { return std::sqrt(std::max(0.0, (q - s * s / frames) / (frames - 1))); };
      p.biasX = sx / frames;
      p.biasY = sy / frames;
      p.sdX = sd(sx, qx);
      p.sdY = sd(sy, qy);
      p.sdT = sd(st, qt);
      if (boundAt(it, k) || k == 0) bound = sixSigmaBound(p.theta, rs, placement, p.offset, p.offset);
      p.bound = bound;
      out.push_back(p);
    }
  }
  return out;
}

struct SweepCheck {
  double worstRatioX = 0, worstRatioY = 0, worstBias = 0;
  double pooledRatioX = 0, pooledRatioY = 0;  ///< √(Σ sd² / Σ (bound/6)²) over the poses
};

// Prints the sweep's table (LCD µm) and sums it up.
SweepCheck summarise(const std::vector<PhaseFigures>& ps) {
  const double s = CameraModel{}.umPerPx();
  SweepCheck c;
  double vx = 0, vy = 0, bx = 0, by = 0;
  for (const PhaseFigures& p : ps) {
    std::printf(
        "θ %+.3f offset %.2f: bias x %+.4f y %+.4f px, 6σ x %.3f y %.3f µm (bound %.3f %.3f: %.2f× %.2f×), θ "
        "%.2e rad (bound %.2e)\n",
        p.theta, p.offset, p.biasX, p.biasY, 6 * s * p.sdX, 6 * s * p.sdY, p.bound.x, p.bound.y,
        6 * s * p.sdX / p.bound.x, 6 * s * p.sdY / p.bound.y, 6 * p.sdT, p.bound.theta);
    c.worstRatioX = std::max(c.worstRatioX, 6 * s * p.sdX / p.bound.x);
    c.worstRatioY = std::max(c.worstRatioY, 6 * s * p.sdY / p.bound.y);
    c.worstBias = std::max({c.worstBias, std::abs(p.biasX), std::abs(p.biasY)});
    vx += p.sdX * p.sdX;
    vy += p.sdY * p.sdY;
    bx += std::pow(p.bound.x / (6 * s), 2);
    by += std::pow(p.bound.y / (6 * s), 2);
  }
  c.pooledRatioX = std::sqrt(vx / bx);
  c.pooledRatioY = std::sqrt(vy / by);
  std::printf("worst 6σ / bound x %.2f y %.2f, pooled x %.3f y %.3f, worst |bias| %.4f px\n", c.worstRatioX,
              c.worstRatioY, c.pooledRatioX, c.pooledRatioY, c.worstBias);
  return c;
}

// The goal at every pose: 6σ ≤ 1.2 × the bound there, |bias| ≤ 0.002 px, each up to the
// scatter of `frames` frames: a standard deviation from n frames has a relative standard error of
// 1/√(2(n − 1)) and the mean one of sd/√n; 3 of each (one pose in ~700 beyond by chance).
void expectEveryPoseNearTheBound(const std::vector<PhaseFigures>& ps, int frames) {
  const double s = CameraModel{}.umPerPx(), rse = 1 / std::sqrt(2.0 * (frames - 1));
  for (const PhaseFigures& p : ps) {
    EXPECT_LE(6 * s * p.sdX / p.bound.x, 1.2 * (1 + 3 * rse)) << "θ " << p.theta << " offset " << p.offset;
    EXPECT_LE(6 * s * p.sdY / p.bound.y, 1.2 * (1 + 3 * rse)) << "θ " << p.theta << " offset " << p.offset;
    EXPECT_LE(std::abs(p.biasX), 0.002 + 3 * p.sdX / std::sqrt(frames)) << "θ " << p.theta << " offset " << p.offset;
    EXPECT_LE(std::abs(p.biasY), 0.002 + 3 * p.sdY / std::sqrt(frames)) << "θ " << p.theta << " offset " << p.offset;
  }
}

TEST(CrosshairPhaseSweep, RestPoseAndQuarterPixelsPerPose) {
  // The servo's rest pose (offset 0: the LCD-Y line centred on a pixel boundary at θ = 0) and the
  // quarter pixels, θ = 0 and 0.01 rad, each pose its own bound, MTP_PHASE_POSE_FRAMES frames
  // (default 100: 6σ within 1.2 × (1 + 3 × 7.1 %) of the bound).
  const char* fr = std::getenv("MTP_PHASE_POSE_FRAMES");
  const int frames = fr ? std::max(3, std::atoi(fr)) : 100;
  const auto ps = sweepPhases(EstimatorConfig{}, {0.0, 0.01}, {0.0, 0.25, 0.5, 0.75}, frames,
                              [](std::size_t, int) { return true; });
  ASSERT_EQ(ps.size(), 8u);
  const SweepCheck c = summarise(ps);
  expectEveryPoseNearTheBound(ps, frames);
  // 800 frames pooled: ±2.5 %.
  EXPECT_LE(c.pooledRatioX, 1.2);
  EXPECT_LE(c.pooledRatioY, 1.2);
}

TEST(CrosshairPhaseSweep, EverySubPixelPhaseIsUnbiasedAndNearTheBound) {
  // θ = 0 and ±0.01 rad, u = v offsets 0, 0.05 … 0.95 px (at θ = 0 the LCD-Y line's X depends on
  // u alone and the LCD-X line's Y on v alone: the diagonal visits every phase of both), 12 frames
  // each; bounds at θ = 0 every quarter pixel (0.270–0.303 µm in X there) and once per other θ.
  // Before the profile fit, the band centroid here: 6σ_X 1.45 µm at offset 0.25 (bimodal: the
  // band's edge pixels enter and leave with the noise), bias ±0.026 px at offsets 0.12 / 0.88.
  const auto ps = sweepPhases(EstimatorConfig{}, {0.0, 0.01, -0.01}, phaseSteps(20), 12,
                              [](std::size_t it, int k) { return it == 0 && k % 5 == 0; });
  ASSERT_EQ(ps.size(), 60u);
  const SweepCheck c = summarise(ps);
  for (const PhaseFigures& p : ps) {
    // 12 frames: the mean scatters by σ/√12 ≈ 0.0004 px, a 6σ by ±21 % (one in 60 beyond 1.5× by
    // chance; the band centroid's bimodal poses were 2–5×).
    const double se = std::max(p.sdX, p.sdY) / std::sqrt(12.0);
    EXPECT_LE(std::abs(p.biasX), 0.002 + 3 * se) << p.theta << " " << p.offset;
    EXPECT_LE(std::abs(p.biasY), 0.002 + 3 * se) << p.theta << " " << p.offset;
  }
  EXPECT_LE(c.worstRatioX, 1.9);
  EXPECT_LE(c.worstRatioY, 1.9);
  // 720 frames pooled: ±2.6 %.
  EXPECT_LE(c.pooledRatioX, 1.2);
  EXPECT_LE(c.pooledRatioY, 1.2);
  EXPECT_GE(c.pooledRatioX, 0.9);  // beating the bound this far would be a bug
  EXPECT_GE(c.pooledRatioY, 0.9);
}

TEST(CrosshairPhaseSweep, FullSweepWhenAsked) {
  // The figure: every pose its own bound, MTP_PHASE_SWEEP_FRAMES frames (default 60; 6σ
  // from 60 frames scatters ±9 %). About 3 min on one core: run with MTP_PHASE_SWEEP=1.
  if (!std::getenv("MTP_PHASE_SWEEP")) GTEST_SKIP() << "set MTP_PHASE_SWEEP=1 (takes minutes)";
  const char* fr = std::getenv("MTP_PHASE_SWEEP_FRAMES");
  const int frames = fr ? std::max(3, std::atoi(fr)) : 60;
  EstimatorConfig cfg;
  if (std::getenv("MTP_PHASE_SWEEP_CENTROID")) cfg.options.modelProfile = false;
  if (std::getenv("MTP_PHASE_SWEEP_MATCHED")) cfg.options.matchedProfile = true;
  const auto ps = sweepPhases(cfg, {0.0, 0.01, -0.01}, phaseSteps(20), frames, [](std::size_t, int) { return true; });
  const SweepCheck c = summarise(ps);
  expectEveryPoseNearTheBound(ps, frames);
  EXPECT_LE(c.pooledRatioX, 1.2);
  EXPECT_LE(c.pooledRatioY, 1.2);
}

}  // namespace
}  // namespace mtp
