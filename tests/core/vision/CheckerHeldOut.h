#pragma once
// Held-out checker frames regenerated from a named seed (issue 18 items 3 and 4): the
// SyntheticCamera renders each draw with its own stripe weights (a camera/LCD pair's spectral
// response, 0.4–1.0 per stripe), any θ, the corner up to ±120/±80 px off-centre, M⁻¹ ±10 %, blur
// 0.5–1.8 px (the PSF on the supersampled grid, so the truth carries no renderer bias), exposure
// from dim to clipped lit quadrants, read noise 2–5 DN, both polarities, any stripe under the
// corner, its own PRNU and mura. Nothing is fitted to these draws: tests pick a seed and a size.

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>

#include "mtp/geometry/Pose2.h"
#include "mtp/optics/SyntheticCamera.h"
#include "mtp/vision/CheckerEstimator.h"

namespace mtp::testing {

/// Ranges of a held-out checker draw.
struct CheckerDrawRanges {
  double weightLo = 0.4, weightHi = 1.0;  ///< per-stripe weight (monochrome response × brightness)
  double magSpan = 0.10;                  ///< M⁻¹ factor 1 ± magSpan
  double blurLo = 0.5, blurHi = 1.8;      ///< PSF σ, px
  double gainLo = 150, gainHi = 900;      ///< DN of a full lit aperture of weight 1
  double noiseLo = 2, noiseHi = 5;        ///< read noise σ, DN
  bool bothPolarities = true;
};

/// One drawn frame with what the draw was (for the report of a failing frame).
struct CheckerDraw {
  RenderedFrame frame;
  double invMagnification = 0;
  std::array<double, 3> weights{};
  double blurPx = 0, gainDn = 0;
  int stripe = 0;  ///< absolute LCD stripe whose left edge is the corner
  TargetPolarity polarity = TargetPolarity::WhiteOnBlack;
  bool ok = false;
};

/// The estimator's config for a held-out checker: the setup's nominal camera and LCD, the polarity
/// the LCD shows, the layout without reference elements (the frames draw dots the estimator is not
/// told about).
inline EstimatorConfig heldOutCheckerConfig(TargetPolarity polarity = TargetPolarity::WhiteOnBlack) {
  EstimatorConfig cfg;
  cfg.layout.pattern = TargetPattern::Checker;
  cfg.layout.polarity = polarity;
  cfg.layout.referenceElements.clear();
  cfg.options.method = EstimatorMethod::Checker;
  return cfg;
}

/// Draw `index` of the set named `seed`: the same (seed, index) always gives the same frame.
inline CheckerDraw drawHeldOutChecker(std::uint64_t seed, int index, const CheckerDrawRanges& r = {}) {
  std::mt19937_64 rng(seed * 7919 + static_cast<std::uint64_t>(index));
  std::uniform_real_distribution<double> u01(0, 1);
  auto uni = [&](double lo, double hi) { return lo + (hi - lo) * u01(rng); };
  CheckerDraw d;
  CameraModel cam;
  cam.invMagnification *= uni(1 - r.magSpan, 1 + r.magSpan);
  RenderSettings rs;
  rs.supersample = 4;
  rs.blurGrid = 4;
  rs.psfSigmaPx = d.blurPx = uni(r.blurLo, r.blurHi);
  rs.gainDn = d.gainDn = uni(r.gainLo, r.gainHi);
  rs.readNoiseDn = uni(r.noiseLo, r.noiseHi);
  for (double& w : rs.stripeWeights) w = uni(r.weightLo, r.weightHi);
  d.weights = rs.stripeWeights;
  rs.prnuSeed = rng() % 100000 + 1;
  rs.muraSeed = rng() % 100000 + 1;
  TargetShot shot;
  shot.layout.pattern = TargetPattern::Checker;
  d.polarity = shot.layout.polarity =
      r.bothPolarities && u01(rng) < 0.3 ? TargetPolarity::BlackOnWhite : TargetPolarity::WhiteOnBlack;
  shot.placement = {static_cast<int>(900 + rng() % 1800), static_cast<int>(300 + rng() % 400)};
  d.stripe = shot.placement.stripeIndex;
  shot.thetaRad = uni(-std::numbers::pi, std::numbers::pi);
  shot.offsetUPx = uni(-120, 120);
  shot.offsetVPx = uni(-80, 80);
  d.invMagnification = cam.invMagnification;
  SyntheticCamera camera(cam, rs);
  auto f = camera.renderShot(LcdGeometry{}, shot, rng());
  EXPECT_TRUE(f.ok()) << (f.ok() ? "" : f.error().message);
  if (f.ok()) d.frame = std::move(*f), d.ok = true;
  return d;
}

}  // namespace mtp::testing
