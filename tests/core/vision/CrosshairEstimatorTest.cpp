// Method 1 on frames of the project's SyntheticCamera (same photometry as the shared data set's
// renderer) with seeded random poses, and on ../shared/data/estimation.
#include "CommonBadFrames.h"
#include "CrosshairBound.h"
#include "SharedFrames.h"
#include "mtp/vision/CrosshairEstimator.h"

#include <gtest/gtest.h>
#include <Eigen/Dense>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <random>

#include <opencv2/imgproc.hpp>

#include "mtp/optics/SyntheticCamera.h"
#include "mtp/target/TargetRasterizer.h"
#include "mtp/vision/FrameInput.h"
#include "mtp/vision/PoseEstimator.h"
#include "mtp/vision/ReferenceDots.h"
#include "mtp/vision/VisionErrc.h"

namespace mtp {
namespace {

constexpr double kPi = std::numbers::pi;

struct Shot {
  RenderedFrame frame;
  double invMag = 0;
};

Shot render(double theta, double du, double dv, double magFactor, const RenderSettings& rs, std::uint64_t seed,
            TargetPlacement placement = {1921, 512}) {
  CameraModel cam;
  cam.invMagnification *= magFactor;
  SyntheticCamera camera(cam, rs);
  TargetShot shot;
  shot.placement = placement;
  shot.thetaRad = theta;
  shot.offsetUPx = du;
  shot.offsetVPx = dv;
  auto f = camera.renderShot(LcdGeometry{}, shot, seed);
  EXPECT_TRUE(f.ok());
  return {f.ok() ? *f : RenderedFrame{}, cam.invMagnification};
}

double angleErr(double a, double b, double period) { return std::abs(wrapPeriod(a - b, period)); }

// The default estimator finds the shot's intersection within 0.05 px and its θ absolute within 1e-3 rad.
void expectFoundWithAbsoluteTheta(const Shot& sh) {
  CrosshairEstimator est(EstimatorConfig{});
  auto r = est.estimate(sh.frame.gray);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_LT(std::hypot(r->xPx - sh.frame.xPx, r->yPx - sh.frame.yPx), 0.05);
  EXPECT_TRUE(r->thetaAbsolute);
  EXPECT_LT(angleErr(r->thetaRad, sh.frame.thetaRad, 2 * kPi), 1e-3);
}

TEST(CrosshairEstimator, RecoversRandomRenderedPosesWithinTolerance) {
  // Held-out style: any rotation, M⁻¹ ±10 % off nominal, blur 0.6-2 px, noise, exposure up to
  // saturation of the lines. The default (model profile) and the matched profile on the same frames.
  std::mt19937 rng(20261213);
  std::uniform_real_distribution<double> th(-kPi, kPi), off(-1, 1), mag(0.9, 1.1), blur(0.6, 2.0), gain(150, 1200),
      noise(2, 6);
  EstimatorConfig matchedCfg;
  matchedCfg.options.matchedProfile = true;
  CrosshairEstimator estimators[2] = {CrosshairEstimator(EstimatorConfig{}), CrosshairEstimator(matchedCfg)};
  const int n = 160;
  struct Score {
    double se = 0, st = 0, sm = 0, maxE = 0;
    int ok = 0, absOk = 0;
  } score[2];
  for (int i = 0; i < n; ++i) {
    RenderSettings rs;
    rs.psfSigmaPx = blur(rng);
    rs.gainDn = gain(rng);
    rs.readNoiseDn = noise(rng);
    const double m = mag(rng);
    const Shot s = render(th(rng), 150 * off(rng), 100 * off(rng), m, rs, 1000 + i);
    for (int k = 0; k < 2; ++k) {
      auto r = estimators[k].estimate(s.frame.gray);
      if (!r.ok()) {
        ADD_FAILURE() << (k ? "matched" : "default") << " frame " << i << ": " << r.error().name() << " "
                      << r.error().message;
        continue;
      }
      Score& c = score[k];
      ++c.ok;
      const double e = std::hypot(r->xPx - s.frame.xPx, r->yPx - s.frame.yPx);
      c.se += e * e;
      c.maxE = std::max(c.maxE, e);
      c.st += std::pow(angleErr(r->thetaRad, s.frame.thetaRad, kPi / 2), 2);
      c.absOk += r->thetaAbsolute && angleErr(r->thetaRad, s.frame.thetaRad, 2 * kPi) < 0.01;
      if (r->dotsMeasured) c.sm += std::pow(r->invMagnification / s.invMag - 1, 2);
    }
  }
  for (int k = 0; k < 2; ++k) {
    const Score& c = score[k];
    ASSERT_EQ(c.ok, n);
    const double rms = std::sqrt(c.se / n), thRmsDeg = std::sqrt(c.st / n) * 180 / kPi, magRms = std::sqrt(c.sm / n);
    RecordProperty(k ? "matched_rms_px" : "rms_px", std::to_string(rms));
    std::cout << (k ? "matched:  " : "default:  ") << "rms " << rms << " px, max " << c.maxE << " px, theta rms "
              << thRmsDeg << " deg, abs " << c.absOk << "/" << n << ", M^-1 rms " << magRms << "\n";
    EXPECT_LE(rms, 0.01) << k;
    EXPECT_LE(c.maxE, 0.05) << k;
    EXPECT_LE(thRmsDeg, 0.005) << k;
    EXPECT_EQ(c.absOk, n) << k;
    EXPECT_LE(magRms, 0.002) << k;
  }
}

TEST(CrosshairEstimator, MatchedProfileHoldsOnALineThatSamplesFewPixelPhasesPerBin) {
  // θ −63.55°: the lit row runs at 1:2 against the pixel rows, so each 4 px bin sees its pixels at
  // two sub-pixel phases, unevenly on the two sides, and bins differ in brightness (R/G/B stripes,
  // M⁻¹ 5 % off the nominal so the along-line model g is smeared). With a fixed amplitude the
  // matched bins wandered ±0.3 px along the line (residual 0.2 px, θ 0.014° off on held-out
  // seed 555): the fixed amplitude, and a profile from every 2nd image line, which at 1:2 sees
  // one sub-pixel phase only. Each bin's amplitude is now free and the profile's line step avoids
  // the slope's period (MatchedBandProfile).
  EstimatorConfig cfg;
  cfg.options.matchedProfile = true;
  CrosshairEstimator matched(cfg), centroid(EstimatorConfig{});
  RenderSettings rs;
  rs.psfSigmaPx = 1.59;
  rs.gainDn = 300;
  for (int i = 0; i < 8; ++i) {
    const Shot s = render(-1.10917 + 0.001 * i, -33.9, -94.6, 1.0504, rs, 40 + i, {120, 111});
    auto r = matched.estimate(s.frame.gray);
    auto c = centroid.estimate(s.frame.gray);
    ASSERT_TRUE(r.ok() && c.ok());
    // Measured: residual 0.03–0.05 px (centroid 0.035), position ≤ 0.007 px, θ ≤ 7e-5 rad; at
    // θ = atan(2) itself (i = 2) the profile is refused and the centroid's estimate stands.
    EXPECT_LT(r->quality.residualRmsPx, 1.6 * c->quality.residualRmsPx) << i;
    EXPECT_LT(std::hypot(r->xPx - s.frame.xPx, r->yPx - s.frame.yPx), i == 2 ? 0.05 : 0.012) << i;
    EXPECT_LT(angleErr(r->thetaRad, s.frame.thetaRad, kPi / 2), 1.2e-4) << i;
  }
}

TEST(CrosshairEstimator, DissertationMethodIsSelectableAndAccurate) {
  EstimatorConfig cfg;
  cfg.options.dissertationMethod = true;
  CrosshairEstimator est(cfg);
  for (int i = 0; i < 5; ++i) {
    const Shot s = render(0.2 + 0.5 * i, 20.0 * i, -10.0 * i, 1.0, RenderSettings{}, 77 + i);
    auto r = est.estimate(s.frame.gray);
    ASSERT_TRUE(r.ok()) << r.error().message;
    EXPECT_NEAR(r->xPx, s.frame.xPx, 0.05);
    EXPECT_NEAR(r->yPx, s.frame.yPx, 0.05);
    EXPECT_GT(r->quality.newtonIterations, 0);
    EXPECT_TRUE(r->thetaAbsolute);
  }
}

TEST(CrosshairEstimator, DotsGiveAbsoluteThetaAndMagnification) {
  const Shot s = render(2.5, -30, 40, 1.07, RenderSettings{}, 5);
  EstimateOverlay ov;
  CrosshairEstimator est(EstimatorConfig{});
  auto r = est.estimate(s.frame.gray, &ov);
  ASSERT_TRUE(r.ok());
  EXPECT_TRUE(r->thetaAbsolute);
  EXPECT_TRUE(r->dotsMeasured);
  EXPECT_LT(angleErr(r->thetaRad, s.frame.thetaRad, 2 * kPi), 1e-3);
  EXPECT_NEAR(r->invMagnification / s.invMag, 1.0, 0.003);
  EXPECT_NEAR(r->lcdPitchVUm, 294.0, 1.0);
  ASSERT_EQ(ov.dots.size(), 4u);
  EXPECT_EQ(r->quality.dotsFound, 4);
  EXPECT_GT(r->quality.pointsLine1, 50);
  EXPECT_GT(r->quality.pointsLine2, 50);
  EXPECT_TRUE(r->quality.converged);
  EXPECT_FALSE(ov.points1.empty());
  // The dissertation's four-difference form (eq. 4.32) agrees with the all-dots form.
  auto m4 = solveMagnification(ov.dots, r->thetaRad, CameraModel{}, LcdGeometry{}, TargetLayout{}, true);
  ASSERT_TRUE(m4.ok());
  EXPECT_NEAR(m4->invMagnification / s.invMag, 1.0, 0.005);
  // Without dots θ is only defined modulo π/2.
  EstimatorConfig nd;
  nd.options.measureDots = false;
  CrosshairEstimator noDots(nd);
  auto r2 = noDots.estimate(s.frame.gray);
  ASSERT_TRUE(r2.ok());
  EXPECT_FALSE(r2->thetaAbsolute);
  EXPECT_LE(std::abs(r2->thetaRad), kPi / 4 + 1e-12);
  EXPECT_LT(angleErr(r2->thetaRad, s.frame.thetaRad, kPi / 2), 1e-3);
}

TEST(CrosshairEstimator, FindsAFaintStripeNextToBrightSpots) {
  // Dim exposure, heavy blur, the lit stripe blue (weight 0.7): its peak (≈ 40 DN above black) lies
  // below 30 % of the contrast that the lit row and bright spots away from the target set (the
  // held-out-style frame that came back "one_line"). The line search retries at 12 %.
  RenderSettings rs;
  rs.gainDn = 148;
  rs.psfSigmaPx = 1.66;
  rs.readNoiseDn = 1.6;
  Shot sh = render(2.14, 18.5, -92.7, 1.045, rs, 646174055, {1922, 512});
  for (const cv::Point c : {cv::Point(60, 435), cv::Point(290, 412), cv::Point(556, 205)})
    cv::circle(sh.frame.gray, c, 7, cv::Scalar(190), cv::FILLED, cv::LINE_AA);
  expectFoundWithAbsoluteTheta(sh);
}

TEST(CrosshairEstimator, FindsAStripeWithinThePixelNoise) {
  // Dim, heavy blur and read noise 8 DN: the blue stripe's peak (≈ 4σ per pixel) is below any
  // per-pixel threshold; the coarse search on the 5×5 box average finds it (the refinement reads
  // the frame itself). A noisy frame with one line and spots stays "one_line".
  RenderSettings rs;
  rs.gainDn = 139;
  rs.psfSigmaPx = 1.77;
  rs.readNoiseDn = 8;
  const Shot sh = render(2.82, 57.7, 5.5, 1.033, rs, 2024, {1922, 512});
  expectFoundWithAbsoluteTheta(sh);
  CrosshairEstimator est(EstimatorConfig{});
  cv::Mat one(480, 640, CV_8UC1, cv::Scalar(6));
  cv::line(one, {40, 400}, {620, 150}, cv::Scalar(120), 5, cv::LINE_AA);
  for (const cv::Point c : {cv::Point(230, 445), cv::Point(545, 130), cv::Point(100, 60)})
    cv::circle(one, c, 7, cv::Scalar(150), cv::FILLED, cv::LINE_AA);
  cv::Mat noise(one.size(), CV_16S);
  cv::randn(noise, 0, 8);
  cv::Mat noisy;
  one.convertTo(noisy, CV_16S);
  noisy += noise;
  noisy.convertTo(one, CV_8U);
  const auto r1 = est.estimate(one);
  ASSERT_FALSE(r1.ok());
  EXPECT_EQ(r1.error().code, VisionErrc::OneLine);
}

TEST(CrosshairEstimator, ABrightSpotOnALineDoesNotTurnTheFit) {
  // A held-out-style frame (scripts/estimation-heldout.py's pose, seed 202 frame 115: dim, σ 1.46
  // px, read noise 5 DN, M⁻¹ +9.5 %) with its two distractors, one a bright spot on the dim lit
  // stripe 348 px from the corner: the spot's bins weigh many times a line bin, and uncapped they
  // turned both lines by 0.005 rad (0.6 px at the corner, θ not absolute).
  RenderSettings rs;
  rs.gainDn = 123.13093773152887;
  rs.psfSigmaPx = 1.4571291996832438;
  rs.readNoiseDn = 5.034711274029843;
  rs.blurGrid = 4;
  rs.prnuSeed = 91;
  rs.muraSeed = 896;
  Shot sh = render(-1.2709419497326089, 64.8625997715481, -57.16349191107448, 8.39123106500446 / 7.6641, rs, 16285090,
                   {172, 53});
  cv::circle(sh.frame.gray, {55, 87}, 8, cv::Scalar(250), cv::FILLED, cv::LINE_AA);
  cv::circle(sh.frame.gray, {425, 228}, 3, cv::Scalar(130), cv::FILLED, cv::LINE_AA);
  expectFoundWithAbsoluteTheta(sh);
}

TEST(CrosshairEstimator, StaticResolutionSixSigmaOverHundredFrames) {
  // One pose, 100 frames, in the conditions of the reference renderer's series, the lit stripe green
  // (weight 1.0). The issue asks ≤ 0.3 µm in X and Y, θ ≤ 5e-5 rad (dissertation: 0.93 / 2.16 µm,
  // 1.34e-4 rad). The default (model profile), the matched profile and the band centroid; frames
  // as SyntheticCamera renders them with seeds 700…, MTP_STATIC_N of them (default 100).
  const RenderSettings rs = seriesConditions();
  const double theta = 0.0087;
  EstimatorConfig mc, cc;
  mc.options.matchedProfile = true;
  cc.options.modelProfile = false;
  CrosshairEstimator estimators[3] = {CrosshairEstimator(EstimatorConfig{}), CrosshairEstimator(mc),
                                      CrosshairEstimator(cc)};
  std::vector<double> xs[3], ys[3], th[3];
  const double s = CameraModel{}.umPerPx();
  RenderSettings rsE = rs;
  rsE.keepExpected = true;
  const Shot sh = render(theta, 0, 0, 1.0, rsE, 1, {1921, 512});
  const int nFrames = std::getenv("MTP_STATIC_N") ? std::atoi(std::getenv("MTP_STATIC_N")) : 100;
  for (int i = 0; i < nFrames; ++i) {
    const cv::Mat frame = noisyFrame(sh.frame.expectedDn, rs, 700 + i);
    for (int m = 0; m < 3; ++m) {
      auto r = estimators[m].estimate(frame);
      ASSERT_TRUE(r.ok());
      const Eigen::Vector2d p = rotation(-sh.frame.thetaRad) * Eigen::Vector2d(r->xPx, r->yPx) * s;
      xs[m].push_back(p.x());
      ys[m].push_back(p.y());
      th[m].push_back(r->thetaRad);
    }
  }
  auto sixSd = [](const std::vector<double>& v) {
    double m = 0, q = 0;
    for (double x : v) m += x;
    m /= v.size();
    for (double x : v) q += (x - m) * (x - m);
    return 6 * std::sqrt(q / (v.size() - 1));
  };
  const SixSigma bound = sixSigmaBound(theta, rs, {1921, 512});
  const SixSigma gaussian = sixSigmaBound(theta, rs, {1921, 512}, 0, 0, PixelLikelihood::Gaussian);
  const SixSigma lines = sixSigmaBound(theta, rs, {1921, 512}, 0, 0, PixelLikelihood::QuantizedClipped, 1, false);
  std::cout << "bound of the lines alone (no dots): x " << lines.x << " µm, y " << lines.y << " µm\n";
  const char* names[3] = {"model profile (default)", "matched profile        ", "band centroid          "};
  for (int m = 0; m < 3; ++m)
    std::cout << "static 6σ, " << names[m] << ": x " << sixSd(xs[m]) << " µm, y " << sixSd(ys[m]) << " µm, θ "
              << sixSd(th[m]) << " rad\n";
  std::cout << "Cramér-Rao bound 6σ:                x " << bound.x << " µm (lit stripe alone " << bound.xStripe
            << "), y " << bound.y << " µm (lit row alone " << bound.yRow << "); Gaussian, E < 250 DN: x " << gaussian.x
            << ", y " << gaussian.y << "\n";
  // The renderer's quantized clipped likelihood: the pixels a few σ above 255 still tell where the
  // edge is (P(255) moves with E), the rounding costs little: X 0.2854 / Y 0.2541 µm against the
  // Gaussian's 0.2879 / 0.2553. 400 frames (MTP_STATIC_N=400): default X 0.3095 (1.085 × the bound),
  // Y 0.2820 (1.110 ×); matched 0.3128 / 0.2835; band centroid 0.3200 / 0.2926. This block of 100
  // (700…799): default 0.3171 / 0.3031.
  EXPECT_LE(bound.x, gaussian.x);
  EXPECT_LE(bound.y, gaussian.y);
  EXPECT_GE(bound.x, 0.97 * gaussian.x);
  EXPECT_GE(bound.y, 0.97 * gaussian.y);
  EXPECT_LT(bound.x, 0.3);
  // The reference dots move with the pose: they carry ~2 % of the bound (0.2903 / 0.2592 µm
  // without them), which an estimator of the lines alone cannot reach.
  EXPECT_LT(bound.x, lines.x);
  EXPECT_LT(bound.y, lines.y);
  EXPECT_LT(lines.x, 1.03 * bound.x);
  EXPECT_LT(lines.y, 1.03 * bound.y);
  EXPECT_LT(bound.x, bound.xStripe);
  EXPECT_LT(bound.y, bound.yRow);
  const double limitX[3] = {1.15, 1.15, 1.22}, limitY[3] = {1.25, 1.25, 1.25};
  for (int m = 0; m < 3; ++m) {
    EXPECT_GT(sixSd(xs[m]), 0.9 * bound.x);  // an estimate that beats the bound this far would be a bug
    EXPECT_GT(sixSd(ys[m]), 0.9 * bound.y);
    EXPECT_LE(sixSd(xs[m]), limitX[m] * bound.x) << names[m];
    EXPECT_LE(sixSd(ys[m]), limitY[m] * bound.y) << names[m];
    EXPECT_LE(sixSd(th[m]), 5e-5);
  }
}

TEST(CrosshairEstimator, StaticResolutionBoundExceedsTargetOnRedAndBlueStripes) {
  // The same conditions with the lit stripe red (weight 0.85) or blue (0.7): less light across the
  // stripe, and the bound itself lies above the issue's 0.3 µm in X (0.308 and 0.350 µm; green
  // 0.285): 0.3 µm in X is out of reach of any unbiased estimator there. Y stays below (the lit row
  // holds all three colours).
  const RenderSettings rs = seriesConditions();
  const SixSigma red = sixSigmaBound(0.0087, rs, {1920, 512}), blue = sixSigmaBound(0.0087, rs, {1922, 512});
  std::cout << "Cramér-Rao bound 6σ, red stripe: x " << red.x << " µm, y " << red.y << " µm; blue stripe: x " << blue.x
            << " µm, y " << blue.y << " µm\n";
  EXPECT_GT(red.x, 0.3);
  EXPECT_GT(blue.x, red.x);
  EXPECT_LT(red.y, 0.3);
  EXPECT_LT(blue.y, 0.3);
}

TEST(CrosshairEstimator, DisplacementSeriesFollowsStripeAndRowSteps) {
  // Tables 4.2/4.3: camera still, target moved on the LCD by one stripe (98 µm) in X or one row
  // (294 µm) in Y per step; step means compared with the true steps.
  CrosshairEstimator est(EstimatorConfig{});
  const CameraModel cam;
  SyntheticCamera camera(cam, RenderSettings{});
  const LcdGeometry lcd;
  TargetShot base;
  base.placement = {1921, 512};
  base.thetaRad = 0.004;
  const CameraPose pose = SyntheticCamera::shotPose(cam, lcd, base);
  double maxDev = 0;
  for (int axis = 0; axis < 2; ++axis) {
    Eigen::Vector2d est0 = Eigen::Vector2d::Zero(), true0 = Eigen::Vector2d::Zero();
    for (int k = 0; k < 10; ++k) {
      TargetPlacement p = base.placement;
      (axis == 0 ? p.stripeIndex : p.rowIndex) += k;
      auto img = rasterizeTarget(lcd, base.layout, p);
      ASSERT_TRUE(img.ok());
      Eigen::Vector2d m = Eigen::Vector2d::Zero(), t = Eigen::Vector2d::Zero();
      const int frames = 3;
      for (int j = 0; j < frames; ++j) {
        auto f = camera.render(*img, pose, 900 + 10 * k + j);
        ASSERT_TRUE(f.ok());
        auto r = est.estimate(f->gray);
        ASSERT_TRUE(r.ok());
        m += Eigen::Vector2d(r->xPx, r->yPx) / frames;
        t += Eigen::Vector2d(f->xPx, f->yPx) / frames;
      }
      if (k == 0) {
        est0 = m;
        true0 = t;
      }
      maxDev = std::max(maxDev, ((m - est0) - (t - true0)).norm() * cam.umPerPx());
    }
  }
  std::cout << "displacement series max deviation " << maxDev << " µm\n";
  EXPECT_LE(maxDev, 0.5);
}

TEST(CrosshairEstimator, BadFramesComeBackWithErrorCodes) {
  CrosshairEstimator est(EstimatorConfig{});
  expectCommonBadFramesRefused(est);
  // One line only.
  cv::Mat one(480, 640, CV_8UC1, cv::Scalar(5));
  cv::line(one, {300, 0}, {340, 479}, cv::Scalar(250), 2);
  EXPECT_EQ(est.estimate(one).error().code, VisionErrc::OneLine);
  // Lines far wider than the setup allows.
  cv::Mat wide(480, 640, CV_8UC1, cv::Scalar(5));
  cv::line(wide, {0, 200}, {639, 230}, cv::Scalar(250), 40);
  cv::line(wide, {300, 0}, {330, 479}, cv::Scalar(250), 40);
  EXPECT_FALSE(est.estimate(wide).ok());
  // A real target seen 3–5× magnified against the setup (its stripes and black matrix resolved,
  // so the thick row breaks into short runs that look like thin lines): still "too wide".
  for (const double invMag : {1.6, 2.2, 2.6}) {
    const Shot big = render(-0.42, 10, 5, invMag / CameraModel{}.invMagnification, RenderSettings{}, 31);
    const auto rb = est.estimate(big.frame.gray);
    ASSERT_FALSE(rb.ok()) << "M⁻¹ " << invMag;
    EXPECT_EQ(rb.error().code, VisionErrc::LineTooWide) << "M⁻¹ " << invMag;
  }
  // Intersection outside the image.
  const Shot out = render(0.3, 400, 0, 1.0, RenderSettings{}, 9);
  auto r = est.estimate(out.frame.gray);
  EXPECT_FALSE(r.ok());
  // A huge frame is refused or finishes (bounded: O(pixels)).
  EstimatorConfig small;
  small.options.maxPixels = 10'000'000;
  CrosshairEstimator capped(small);
  EXPECT_EQ(capped.estimate(cv::Mat(6000, 8000, CV_8UC1, cv::Scalar(0))).error().code, VisionErrc::TooLarge);
  // Under the default 50 Mpx limit an 8000×6000 frame is processed (O(pixels) passes; timed in
  // mtp-bench BM_CrosshairEstimate8000x6000): a blank one comes back "no_target".
  EXPECT_EQ(est.estimate(cv::Mat(6000, 8000, CV_8UC1, cv::Scalar(5))).error().code, VisionErrc::NoTarget);
}

TEST(CrosshairEstimator, ColourAndSixteenBitFramesAreConverted) {
  const Shot s = render(-0.4, 10, 5, 1.0, RenderSettings{}, 21);
  cv::Mat colour, deep;
  cv::cvtColor(s.frame.gray, colour, cv::COLOR_GRAY2BGR);
  s.frame.gray.convertTo(deep, CV_16U, 257.0);
  PoseEstimator pe(EstimatorConfig{});
  auto a = pe.estimate(colour), b = pe.estimate(deep), c = pe.estimate(s.frame.gray);
  ASSERT_TRUE(a.ok() && b.ok() && c.ok());
  EXPECT_NEAR(a->xPx, c->xPx, 1e-9);
  EXPECT_NEAR(b->xPx, c->xPx, 1e-9);
  EXPECT_EQ(pe.estimate(cv::Mat(10, 10, CV_8UC2)).error().code, VisionErrc::UnsupportedFormat);
}

TEST(CrosshairEstimator, RoiTrackingGivesTheSameEstimate) {
  EstimatorConfig cfg;
  cfg.options.trackRoi = true;
  CrosshairEstimator tracked(cfg);
  CrosshairEstimator full(EstimatorConfig{});
  for (int i = 0; i < 4; ++i) {
    const Shot s = render(0.1 + 0.01 * i, 2.0 * i, -1.0 * i, 1.0, RenderSettings{}, 300 + i);
    auto a = tracked.estimate(s.frame.gray), b = full.estimate(s.frame.gray);
    ASSERT_TRUE(a.ok() && b.ok());
    EXPECT_NEAR(a->xPx, b->xPx, 0.01);
    EXPECT_NEAR(a->yPx, b->yPx, 0.01);
  }
}

TEST(CrosshairEstimator, TrackedStartFollowsSmallMotionAndAgreesWithCold) {
  // Closed loop: the target moves a few hundredths of a pixel per frame. The tracked start
  // (previous lines and bands, no line search, no wide pass) must give the cold estimate within
  // noise-level differences of the iteration's start, converged, with the dots.
  EstimatorConfig cfg;
  cfg.options.trackRoi = true;
  CrosshairEstimator tracked(cfg);
  CrosshairEstimator cold(EstimatorConfig{});
  double maxDiff = 0;
  for (int i = 0; i < 8; ++i) {
    const Shot s = render(0.1 + 2e-5 * i, 5 + 0.04 * i, -3 - 0.03 * i, 1.0, RenderSettings{}, 700 + i);
    auto a = tracked.estimate(s.frame.gray), b = cold.estimate(s.frame.gray);
    ASSERT_TRUE(a.ok() && b.ok());
    maxDiff = std::max(maxDiff, std::hypot(a->xPx - b->xPx, a->yPx - b->yPx));
    EXPECT_NEAR(a->xPx, s.frame.xPx, 0.02);
    EXPECT_NEAR(a->yPx, s.frame.yPx, 0.02);
    EXPECT_TRUE(a->quality.converged);
    EXPECT_TRUE(a->thetaAbsolute);
  }
  std::cout << "tracked vs cold: max difference " << maxDiff << " px\n";
  EXPECT_LE(maxDiff, 0.003);
  // A jump far beyond the bands falls back to the cold path and still finds the target.
  const Shot far = render(0.6, -80, 60, 1.0, RenderSettings{}, 799);
  auto r = tracked.estimate(far.frame.gray);
  ASSERT_TRUE(r.ok());
  EXPECT_NEAR(r->xPx, far.frame.xPx, 0.02);
  EXPECT_NEAR(r->yPx, far.frame.yPx, 0.02);
  // A smaller frame with the tracked start outside it, then a target again: error, then found.
  cv::Mat half;
  cv::resize(far.frame.gray(cv::Rect(0, 0, 200, 150)), half, cv::Size(100, 75));
  EXPECT_FALSE(tracked.estimate(half).ok());
  auto again = tracked.estimate(far.frame.gray);
  ASSERT_TRUE(again.ok());
  EXPECT_NEAR(again->xPx, far.frame.xPx, 0.02);
}

// ../shared/data/estimation, scored like score_estimates.py.
TEST(CrosshairEstimator, SharedDataSetMeetsTheIssueNumbers) {
  const std::filesystem::path dir = std::filesystem::path(MTP_SHARED_DIR) / "data/estimation";
  if (!std::filesystem::exists(dir / "crosshair")) GTEST_SKIP() << "no shared data";
  CrosshairEstimator est(EstimatorConfig{});
  int absOk = 0;
  const SharedFrameScore s =
      scoreSharedFrames(dir / "crosshair", est, [&](const PoseEstimate& r, const nlohmann::json& truth, const auto&) {
        absOk += r.thetaAbsolute && angleErr(r.thetaRad, truth["theta_rad"].get<double>(), 2 * kPi) < 0.01;
      });
  ASSERT_GT(s.n, 0);
  EXPECT_LE(s.rmsPx, 0.01);
  EXPECT_LE(s.maxPx, 0.05);
  EXPECT_EQ(absOk, s.n);
  // Bad inputs: every must-fail case fails, nothing crashes.
  PoseEstimator pe(EstimatorConfig{});
  for (const char* name : {"black", "noise", "only_vertical", "tiny", "white", "truncated", "empty", "text"}) {
    auto img = readGray8(dir / "bad" / (std::string(name) + ".png"));
    if (!img.ok()) continue;
    EXPECT_FALSE(pe.estimate(*img).ok()) << name;
  }
}

}  // namespace
}  // namespace mtp
