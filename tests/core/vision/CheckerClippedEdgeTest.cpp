// CheckerClippedEdge: the stripe-direction edge of a clipped checker from the feet of its halves,
// on SyntheticCamera frames whose truth (corner, θ, LCD µm per px) is known.
#include "../../../core/vision/CheckerClippedEdge.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "mtp/optics/SyntheticCamera.h"

namespace mtp {
namespace {

struct Shot {
  RenderedFrame frame;
  double umPerPx = 0;
};

Shot clippedChecker(double theta, double magFactor, int stripeIndex, double sigma, double gain, bool noisy) {
  CameraModel cam;
  cam.invMagnification *= magFactor;
  RenderSettings rs;
  rs.psfSigmaPx = sigma;
  rs.gainDn = gain;
  rs.blurGrid = 2;  // PSF on a grid finer than the pixels, before their integration
  if (!noisy) rs.readNoiseDn = rs.shotDnPerE = rs.prnu = rs.lcdMura = rs.vignetting = 0;
  SyntheticCamera camera(cam, rs);
  TargetShot shot;
  shot.layout.pattern = TargetPattern::Checker;
  shot.layout.referenceElements.clear();
  shot.placement = {stripeIndex, 512};
  shot.thetaRad = theta;
  shot.offsetUPx = 17.3;
  shot.offsetVPx = -9.1;
  auto f = camera.renderShot(LcdGeometry{}, shot, 42);
  EXPECT_TRUE(f.ok());
  return {f.ok() ? *f : RenderedFrame{}, cam.umPerPx()};
}

detail::ClippedEdgeInput inputFor(const Shot& s, double offsetPx) {
  const LcdGeometry lcd;
  detail::ClippedEdgeInput in;
  in.n = Eigen::Vector2d(std::cos(s.frame.thetaRad), std::sin(s.frame.thetaRad));  // LCD +X
  in.x0 = Eigen::Vector2d(s.frame.xPx, s.frame.yPx) + offsetPx * in.n;
  in.periodPx = lcd.pitchHUm / CameraModel{}.umPerPx();
  in.exclusion = 5.5 * in.periodPx * 1.1;
  in.stripeFill = lcd.stripeFill;
  in.rowFill = lcd.rowFill;
  in.pitchHUm = lcd.pitchHUm, in.pitchVUm = lcd.pitchVUm;
  in.umPerPxNominal = CameraModel{}.umPerPx();
  in.sigmaPx = 1;
  return in;
}

TEST(CheckerClippedEdge, FindsTheStripeBoundaryAndRowPitchOfFullyClippedFrames) {
  // Every stripe phase (the stripe next to the edge weighs 0.85, 1 or 0.7 on one side and 0.7,
  // 0.85 or 1 on the other), M⁻¹ off the nominal, the line started 0.2 px off the boundary.
  // Measured: boundary within 0.015 px (the kernel alone: 0.05–0.19 px), pitch within 0.05 %.
  int k = 0;
  for (const double theta : {0.4, 1.2, -2.6}) {
    for (const int stripe : {1500, 1501, 1502}) {
      const double mag = 0.94 + 0.04 * (k++ % 4);
      const Shot s = clippedChecker(theta, mag, stripe, 1.3, 1100, false);
      const auto fit = detail::fitClippedStripeEdge(s.frame.gray, inputFor(s, 0.2));
      ASSERT_TRUE(fit.ok) << fit.why;
      EXPECT_NEAR(fit.offsetPx, -0.2, 0.025) << "theta " << theta << " stripe " << stripe;
      EXPECT_NEAR(fit.umPerPx / s.umPerPx, 1.0, 0.001) << "theta " << theta << " stripe " << stripe;
      EXPECT_NEAR(fit.sigmaPx, 1.3, 0.1);
      // Fully clipped: the weights (α, β, γ from the edge into +LCD X) come from the row edge's
      // feet; the renderer's 0.85/1/0.7 over their mean (measured within 0.065).
      const double w[3] = {0.85, 1.0, 0.7}, mean = (0.85 + 1.0 + 0.7) / 3;
      ASSERT_TRUE(fit.weightsMeasured) << "theta " << theta << " stripe " << stripe;
      for (int k = 0; k < 3; ++k)
        EXPECT_NEAR(fit.stripeWeights[k], w[(stripe + k) % 3] / mean, 0.07)
            << "theta " << theta << " stripe " << stripe;
    }
  }
}

TEST(CheckerClippedEdge, EdgeAlongAPixelAxisIsFittedFromItsSparsePhases) {
  // θ = 0 (every pixel of a half at the same sub-pixel phase of d: a quarter-pixel bin in four
  // filled) and θ just off it (a half's d drifts by < 1 px: one phase in four missing, no full
  // 1 px windows). Both were refused ("too few unclipped bins") and fell back to the clipped
  // texture's b, 0.07–0.1 px off on held-out-style frames.
  for (const double theta : {0.0, 0.004, std::numbers::pi / 2, -std::numbers::pi / 2 + 0.003}) {
    for (const int stripe : {1500, 1502}) {
      const Shot s = clippedChecker(theta, 1.0, stripe, 1.0, 900, false);
      const auto fit = detail::fitClippedStripeEdge(s.frame.gray, inputFor(s, 0.2));
      ASSERT_TRUE(fit.ok) << fit.why << " theta " << theta;
      EXPECT_NEAR(fit.offsetPx, -0.2, 0.03) << "theta " << theta << " stripe " << stripe;
    }
  }
}

TEST(CheckerClippedEdge, FrameWithoutAnEdgeIsRefusedWithAReason) {
  const Shot s = clippedChecker(0.4, 1.0, 1500, 1.3, 1100, true);
  cv::Mat flat(s.frame.gray.size(), CV_8UC1, cv::Scalar(255));
  const auto fit = detail::fitClippedStripeEdge(flat, inputFor(s, 0));
  EXPECT_FALSE(fit.ok);
  EXPECT_FALSE(fit.why.empty());
  cv::Mat dark(s.frame.gray.size(), CV_8UC1, cv::Scalar(7));
  EXPECT_FALSE(detail::fitClippedStripeEdge(dark, inputFor(s, 0)).ok);
}

}  // namespace
}  // namespace mtp
