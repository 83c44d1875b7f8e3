// Method 2 (checker) on frames of the project's SyntheticCamera with seeded random poses (every
// stripe phase, both polarities, M⁻¹ ±10 %, heavier blur), and on ../shared/data/estimation.
#include "CommonBadFrames.h"
#include "SharedFrames.h"
#include "mtp/vision/CheckerEstimator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <random>

#include <opencv2/imgproc.hpp>

#include "mtp/optics/SyntheticCamera.h"
#include "mtp/vision/FrameInput.h"
#include "mtp/vision/VisionErrc.h"

namespace mtp {
namespace {

constexpr double kPi = std::numbers::pi;

struct CheckerShot {
  RenderedFrame frame;
  double invMag = 0;
};

CheckerShot renderChecker(double theta, double du, double dv, double magFactor, const RenderSettings& rs,
                          std::uint64_t seed, int stripeIndex, TargetPolarity polarity = TargetPolarity::WhiteOnBlack,
                          int rowIndex = 512) {
  CameraModel cam;
  cam.invMagnification *= magFactor;
  SyntheticCamera camera(cam, rs);
  TargetShot shot;
  shot.layout.pattern = TargetPattern::Checker;
  shot.layout.polarity = polarity;
  shot.placement = {stripeIndex, rowIndex};
  shot.thetaRad = theta;
  shot.offsetUPx = du;
  shot.offsetVPx = dv;
  auto f = camera.renderShot(LcdGeometry{}, shot, seed);
  EXPECT_TRUE(f.ok());
  return {f.ok() ? *f : RenderedFrame{}, cam.invMagnification};
}

// Ranges of a seeded random checker shot: any rotation, the corner up to ±120/±80 px off-centre,
// M⁻¹ factor 1 ± magSpan, blur σ (px), gain and read noise (DN), lit stripe 900…2700.
struct CheckerRanges {
  double magSpan = 0.1, blurLo = 0.6, blurHi = 1.6, gainLo = 150, gainHi = 330, noiseLo = 2, noiseHi = 5;
};

CheckerShot randomChecker(std::mt19937& rng, const CheckerRanges& c, std::uint64_t seed,
                          TargetPolarity polarity = TargetPolarity::WhiteOnBlack) {
  std::uniform_real_distribution<double> th(-kPi, kPi), off(-1, 1), mag(1 - c.magSpan, 1 + c.magSpan),
      blur(c.blurLo, c.blurHi), gain(c.gainLo, c.gainHi), noise(c.noiseLo, c.noiseHi);
  std::uniform_int_distribution<int> stripe(900, 2700);
  RenderSettings rs;
  rs.psfSigmaPx = blur(rng);
  rs.gainDn = gain(rng);
  rs.readNoiseDn = noise(rng);
  const double theta = th(rng), du = 120 * off(rng), dv = 80 * off(rng), m = mag(rng);
  const int s = stripe(rng);
  return renderChecker(theta, du, dv, m, rs, seed, s, polarity);
}

EstimatorConfig checkerConfig() {
  EstimatorConfig cfg;
  cfg.layout.pattern = TargetPattern::Checker;
  cfg.layout.referenceElements.clear();
  cfg.options.method = EstimatorMethod::Checker;
  return cfg;
}

// The checker estimator finds the shot's corner within `tolPx`.
void expectCornerWithin(const CheckerShot& sh, double tolPx) {
  CheckerEstimator est(checkerConfig());
  auto r = est.estimate(sh.frame.gray);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_LT(std::hypot(r->xPx - sh.frame.xPx, r->yPx - sh.frame.yPx), tolPx);
}

TEST(CheckerEstimator, RecoversRandomRenderedCheckersWithinTolerance) {
  // Held-out style: any rotation, every stripe phase (the stripe weights 0.85/1/0.7 move the
  // stripe-direction edge by −0.13…+0.27 px before correction), M⁻¹ ±10 %, blur 0.6–1.6 px,
  // noise 2–5 DN, both polarities, up to slightly clipped lit stripes. Reference dots are drawn
  // (the default layout) although the estimator is not told about them.
  std::mt19937 rng(4242);
  CheckerEstimator est(checkerConfig());
  const int n = 24;
  double se = 0, maxE = 0, sm = 0, st = 0;
  for (int i = 0; i < n; ++i) {
    const auto pol = i % 3 == 2 ? TargetPolarity::BlackOnWhite : TargetPolarity::WhiteOnBlack;
    const CheckerShot shot = randomChecker(rng, {}, 500 + i, pol);
    auto r = est.estimate(shot.frame.gray);
    ASSERT_TRUE(r.ok()) << "frame " << i << ": " << r.error().name() << " " << r.error().message;
    const double e = std::hypot(r->xPx - shot.frame.xPx, r->yPx - shot.frame.yPx);
    se += e * e;
    maxE = std::max(maxE, e);
    sm += std::pow(r->invMagnification / shot.invMag - 1, 2);
    st += std::pow(wrapPeriod(r->thetaRad - shot.frame.thetaRad, kPi / 2), 2);
  }
  const double rms = std::sqrt(se / n), magRms = std::sqrt(sm / n), thRmsDeg = std::sqrt(st / n) * 180 / kPi;
  std::cout << "rendered checkers: rms " << rms << " px, max " << maxE << " px, theta rms " << thRmsDeg
            << " deg, M^-1 rms " << magRms << "\n";
  EXPECT_LE(rms, 0.03);  // issue 3 (measured 0.015)
  EXPECT_LE(maxE, 0.06);
  EXPECT_LE(thRmsDeg, 0.01);
  EXPECT_LE(magRms, 0.002);  // M⁻¹ from the row pitch of the texture
}

TEST(CheckerEstimator, SaturatedCheckersStayOnTheCorner) {
  // Issue 3 held-out extremes: gain 450–1400 DN (lit quadrants ≈ 0.58·gain, so partly to fully
  // clipped at 255), blur up to 1.8 px, corner far off-centre (the halves of each edge unequal).
  // Clipping blooms each edge half towards its dark side by up to ~1 px (half-step removal), and
  // by amounts that differ with the weight of the stripe next to the edge; the stripe edge comes
  // from the unclipped feet of its halves (CheckerClippedEdge), M⁻¹ from the rows seen there.
  std::mt19937 rng(777);
  CheckerEstimator est(checkerConfig());
  const int n = 10;
  double se = 0, maxE = 0, sm = 0;
  for (int i = 0; i < n; ++i) {
    const CheckerShot shot =
        randomChecker(rng, {.magSpan = 0.07, .blurHi = 1.8, .gainLo = 450, .gainHi = 1400}, 900 + i);
    auto r = est.estimate(shot.frame.gray);
    ASSERT_TRUE(r.ok()) << "frame " << i << ": " << r.error().name() << " " << r.error().message;
    const double e = std::hypot(r->xPx - shot.frame.xPx, r->yPx - shot.frame.yPx);
    se += e * e;
    maxE = std::max(maxE, e);
    sm += std::pow(r->invMagnification / shot.invMag - 1, 2);
  }
  const double rms = std::sqrt(se / n), magRms = std::sqrt(sm / n);
  std::cout << "saturated checkers: rms " << rms << " px, max " << maxE << " px, M^-1 rms " << magRms << "\n";
  EXPECT_LE(rms, 0.03);      // measured 0.016 (0.13 with the texture's b only, 0.36 without the half-step removal)
  EXPECT_LE(maxE, 0.07);     // measured 0.034 (0.25, 0.65)
  EXPECT_LE(magRms, 0.002);  // measured 0.0008 (the setup's nominal when the lit texture clips: 0.05)
}

TEST(CheckerEstimator, ASpotNextToAClippedStripeEdgeIsLeftOut) {
  // A clipped held-out-style checker (gain 674, σ 1.39 px) with a bright spot on the dark side of
  // the stripe-direction edge, 175 px from the corner: it lit the feet that carry the edge (0.37 px
  // along LCD X); the along-edge segment it falls in is left out of the feet.
  RenderSettings rs;
  rs.gainDn = 673.93;
  rs.psfSigmaPx = 1.3888;
  rs.readNoiseDn = 4.77;
  rs.blurGrid = 4;
  rs.prnuSeed = 411;
  rs.muraSeed = 389;
  CheckerShot sh = renderChecker(0.16649, -84.165, 45.701, 7.92698 / 7.6641, rs, 211785370, 270);
  cv::circle(sh.frame.gray, {270, 115}, 5, cv::Scalar(207), cv::FILLED);
  expectCornerWithin(sh, 0.06);
}

TEST(CheckerEstimator, HeavyBlurDimCheckerNearTheFrameEdgeKeepsItsStripeShift) {
  // σ 1.8 px, dim, no noise, the corner 110/85 px off-centre (the lower quadrants' texture windows
  // are short): the windows' mean level leaked into the stripe harmonic and moved the stripe shift
  // (0.0245 px off here, 0.065 on the held-out-style render of this pose); the harmonic is taken
  // about each window's mean (0.0085).
  RenderSettings rs = RenderSettings::noiseless();
  rs.gainDn = 125.5;
  rs.psfSigmaPx = 1.8;
  rs.blurGrid = 4;
  CheckerShot sh = renderChecker(-0.8299, 109.34, 84.64, 7.84765 / 7.6641, rs, 1, 243);
  expectCornerWithin(sh, 0.015);
}

TEST(CheckerEstimator, ASpotOnADarkDiagonalLeavesTheQuadrantsAlternating) {
  // A dim checker (gain 124) with a bright spot 72 px from the corner on a dark quadrant's
  // diagonal: the mean of the diagonal's samples put that quadrant within half the contrast of the
  // lit ones ("no_target"); their median does not.
  RenderSettings rs;
  rs.gainDn = 123.5;
  rs.psfSigmaPx = 0.80;
  rs.readNoiseDn = 2.07;
  rs.blurGrid = 4;
  CheckerShot sh = renderChecker(-0.63049, 4.247, 49.215, 7.36815 / 7.6641, rs, 559801751, 267);
  cv::circle(sh.frame.gray, {310, 361}, 8, cv::Scalar(212), cv::FILLED);
  cv::circle(sh.frame.gray, {472, 402}, 8, cv::Scalar(196), cv::FILLED);
  expectCornerWithin(sh, 0.05);
}

TEST(CheckerEstimator, FeetPastAnOuterCornerAreLeftOut) {
  // Strongly clipped (gain 1000, σ 1.58 px), the corner 50 rows below the LCD's top: the row edge
  // runs 330 px to the lit square's outer corner (the panel's edge) and on, dark on both sides, with
  // the square's other side crossing its band. Those feet gave the stripe weights 20 % off and the
  // stripe edge 0.14 px along LCD X (without read and shot noise); only the segments where the edge
  // is there count.
  RenderSettings rs;
  rs.readNoiseDn = 0;
  rs.shotDnPerE = 0;
  rs.gainDn = 1002.65;
  rs.psfSigmaPx = 1.5803;
  rs.blurGrid = 4;
  rs.prnuSeed = 964;
  rs.muraSeed = 537;
  CheckerShot sh =
      renderChecker(-1.27423, 138.87, 26.10, 7.79828 / 7.6641, rs, 1, 178, TargetPolarity::WhiteOnBlack, 50);
  expectCornerWithin(sh, 0.04);
}

TEST(CheckerEstimator, RowEdgeOfNoisyUnclippedCheckersUsesTheSymmetricBand) {
  // The row edge's transition is symmetric about it, so its band is P/2 + 3σκ wide whatever the
  // blur (the stripe edge keeps + 1.5σ): less of K's noisy end lobes. Unclipped frames, heavy read
  // noise, any rotation, M⁻¹ ±10 %, blur 0.5–1.8 px. The corner's error along LCD Y (the row
  // edge's normal) measured 0.0102 px RMS; with the stripe edge's band on both edges 0.0165.
  std::mt19937 rng(31337);
  CheckerEstimator est(checkerConfig());
  const int n = 30;
  double sy = 0, sx = 0;
  for (int i = 0; i < n; ++i) {
    const CheckerShot shot = randomChecker(
        rng, {.blurLo = 0.5, .blurHi = 1.8, .gainLo = 130, .gainHi = 250, .noiseLo = 5, .noiseHi = 8}, 3100 + i);
    auto r = est.estimate(shot.frame.gray);
    ASSERT_TRUE(r.ok()) << "frame " << i << ": " << r.error().name() << " " << r.error().message;
    const double dx = r->xPx - shot.frame.xPx, dy = r->yPx - shot.frame.yPx, t = shot.frame.thetaRad;
    sx += std::pow(std::cos(t) * dx + std::sin(t) * dy, 2);
    sy += std::pow(-std::sin(t) * dx + std::cos(t) * dy, 2);
  }
  const double rmsX = std::sqrt(sx / n), rmsY = std::sqrt(sy / n);
  std::cout << "noisy unclipped checkers: error along LCD X " << rmsX << " px, along LCD Y " << rmsY << " px RMS\n";
  EXPECT_LE(rmsY, 0.013);
  EXPECT_LE(std::hypot(rmsX, rmsY), 0.03);  // measured 0.016
}

TEST(CheckerEstimator, EveryStripePhaseLandsOnTheStripeEdge) {
  // Same pose, the corner on an R, G and B stripe: before the stripe-weight correction the three
  // errors along LCD X were −0.13, −0.13 and +0.27 px.
  CheckerEstimator est(checkerConfig());
  RenderSettings rs;
  rs.gainDn = 250;  // lit stripes below saturation
  for (int k = 0; k < 3; ++k) {
    const CheckerShot s = renderChecker(0.37, 15, -10, 1.0, rs, 77, 1500 + k);
    auto r = est.estimate(s.frame.gray);
    ASSERT_TRUE(r.ok()) << r.error().message;
    EXPECT_LT(std::hypot(r->xPx - s.frame.xPx, r->yPx - s.frame.yPx), 0.04) << "stripe " << k;
  }
}

TEST(CheckerEstimator, DissertationMethodIsSelectable) {
  EstimatorConfig cfg = checkerConfig();
  cfg.options.dissertationMethod = true;
  CheckerEstimator lit(cfg);
  const CheckerShot s = renderChecker(0.2, 10, 5, 1.0, RenderSettings{}, 5, 1921);
  auto r = lit.estimate(s.frame.gray);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_LT(std::hypot(r->xPx - s.frame.xPx, r->yPx - s.frame.yPx), 0.6);
}

TEST(CheckerEstimator, BadFramesComeBackWithErrorCodes) {
  CheckerEstimator est(checkerConfig());
  expectCommonBadFramesRefused(est);
  // One edge only (a half-plane).
  cv::Mat half(480, 640, CV_8UC1, cv::Scalar(5));
  half(cv::Rect(0, 0, 320, 480)).setTo(200);
  EXPECT_FALSE(est.estimate(half).ok());
  // The corner of one bright rectangle: one lit quadrant, not two.
  cv::Mat rect(480, 640, CV_8UC1, cv::Scalar(5));
  rect(cv::Rect(100, 80, 260, 200)).setTo(200);
  cv::GaussianBlur(rect, rect, cv::Size(5, 5), 1.0);
  EXPECT_FALSE(est.estimate(rect).ok());
  // Corner outside the image.
  const CheckerShot out = renderChecker(0.3, 420, 0, 1.0, RenderSettings{}, 9, 1921);
  EXPECT_FALSE(est.estimate(out.frame.gray).ok());
  EstimatorConfig small = checkerConfig();
  small.options.maxPixels = 10'000'000;
  CheckerEstimator capped(small);
  EXPECT_EQ(capped.estimate(cv::Mat(6000, 8000, CV_8UC1, cv::Scalar(0))).error().code, VisionErrc::TooLarge);
}

// ../shared/data/estimation/checker, scored like score_estimates.py (issue 3: RMS ≤ 0.03 px).
TEST(CheckerEstimator, SharedDataSetMeetsTheIssueNumbers) {
  const std::filesystem::path dir = std::filesystem::path(MTP_SHARED_DIR) / "data/estimation/checker";
  if (!std::filesystem::exists(dir)) GTEST_SKIP() << "no shared data";
  CheckerEstimator est(checkerConfig());
  const SharedFrameScore s =
      scoreSharedFrames(dir, est, [](const PoseEstimate& r, const nlohmann::json& truth, const auto& path) {
        EXPECT_NEAR(r.invMagnification / truth["inv_magnification"].get<double>(), 1.0, 0.002) << path;
      });
  ASSERT_GT(s.n, 0);
  EXPECT_LE(s.rmsPx, 0.03);  // issue 3 (measured 0.008)
  EXPECT_LE(s.maxPx, 0.04);
}

}  // namespace
}  // namespace mtp
