#include "mtp/optics/SyntheticCamera.h"

#include <gtest/gtest.h>

#include <cmath>

#include "mtp/optics/OpticsErrc.h"
#include "mtp/target/TargetErrc.h"
#include "mtp/target/TargetRasterizer.h"

using namespace mtp;

namespace {

/// Intensity-weighted centroid (eq. 4.10) of `img − bg` along row v over columns [u0, u1].
double rowCentroid(const cv::Mat& img, int v, int u0, int u1, double bg) {
  double s = 0, su = 0;
  for (int u = u0; u <= u1; ++u) {
    const double w = img.at<float>(v, u) - bg;
    s += w;
    su += w * u;
  }
  return su / s;
}

double colCentroid(const cv::Mat& img, int u, int v0, int v1, double bg) {
  double s = 0, sv = 0;
  for (int v = v0; v <= v1; ++v) {
    const double w = img.at<float>(v, u) - bg;
    s += w;
    sv += w * v;
  }
  return sv / s;
}

/// Centroid of the whole image minus bg.
Eigen::Vector2d imageCentroid(const cv::Mat& img, double bg) {
  double s = 0, su = 0, sv = 0;
  for (int v = 0; v < img.rows; ++v)
    for (int u = 0; u < img.cols; ++u) {
      const double w = img.at<float>(v, u) - bg;
      s += w, su += w * u, sv += w * v;
    }
  return {su / s, sv / s};
}

RenderSettings geometric() {
  RenderSettings s = RenderSettings::noiseless();
  s.keepExpected = true;
  s.gainDn = 200;
  return s;
}

}  // namespace

TEST(SyntheticCamera, UniformWhiteLcdGivesExpectedMeanLevel) {
  const CameraModel cam;
  LcdImage lcd;
  lcd.rgb = cv::Mat(lcd.lcd.rows, lcd.lcd.columns, CV_8UC3, cv::Scalar::all(255));
  RenderSettings s = geometric();
  s.stripeWeights = {1.0, 1.0, 1.0};
  s.blackLeak = 0;
  SyntheticCamera camera(cam, s);
  const CameraPose pose{0.2, 150000.0, 150000.0};
  auto f = camera.render(lcd, pose, 1);
  ASSERT_TRUE(f.ok());
  // Aperture fraction 0.8 × 0.85 of gain 200 on black 5.
  EXPECT_NEAR(cv::mean(f->expectedDn)[0], 5.0 + 200 * 0.8 * 0.85, 0.5);
  EXPECT_NEAR(cv::mean(f->gray)[0], 5.0 + 200 * 0.8 * 0.85, 0.6);
  s.stripeWeights = {0.85, 1.0, 0.7};
  s.blackLeak = 0.003;
  camera.setSettings(s);
  f = camera.render(lcd, pose, 1);
  EXPECT_NEAR(cv::mean(f->expectedDn)[0], 5.0 + 200 * (0.003 + 0.997 * 0.68 * (0.85 + 1.0 + 0.7) / 3), 0.5);
}

TEST(SyntheticCamera, DarkLcdGivesBlackPlusLeakAndReadNoise) {
  const CameraModel cam;
  LcdImage lcd;
  lcd.rgb = cv::Mat(lcd.lcd.rows, lcd.lcd.columns, CV_8UC3, cv::Scalar::all(0));
  RenderSettings s;
  s.gainDn = 1000;
  s.vignetting = 0;
  s.prnu = 0;
  s.readNoiseDn = 4.0;
  s.blackDn = 20;
  SyntheticCamera camera(cam, s);
  const auto f = camera.render(lcd, {0.0, 150000.0, 150000.0}, 7);
  ASSERT_TRUE(f.ok());
  cv::Scalar mean, sd;
  cv::meanStdDev(f->gray, mean, sd);
  EXPECT_NEAR(mean[0], 23.0, 0.05);
  // σ² = read² + shot·signal + quantisation 1/12.
  EXPECT_NEAR(sd[0], std::sqrt(16.0 + 0.25 * 3.0 + 1.0 / 12), 0.05);
}

TEST(SyntheticCamera, NoiselessSymmetricLinesPutCentroidsOnTheTruth) {
  const CameraModel cam;
  const LcdGeometry lcd;
  TargetShot shot;
  shot.layout.referenceElements.clear();
  shot.placement = {1921, 512};
  SyntheticCamera camera(cam, geometric());
  for (const double du : {0.0, 0.5, 3.0}) {
    for (const double theta : {0.0, std::acos(-1.0) / 2}) {
      shot.thetaRad = theta;
      shot.offsetUPx = du;
      shot.offsetVPx = -du;
      const auto f = camera.renderShot(lcd, shot, 3);
      ASSERT_TRUE(f.ok());
      const double bg = 5.0 + 200 * 0.003;
      const cv::Mat& e = f->expectedDn;
      const int u = static_cast<int>(std::lround(f->xPx)), v = static_cast<int>(std::lround(f->yPx));
      // θ = 0: vertical LCD line is vertical in the image; θ = π/2 it is horizontal.
      if (theta == 0.0) {
        EXPECT_NEAR(rowCentroid(e, v + 60, u - 10, u + 10, bg), f->xPx, 1e-3);
        EXPECT_NEAR(colCentroid(e, u - 70, v - 10, v + 10, bg), f->yPx, 1e-3);
      } else {
        EXPECT_NEAR(colCentroid(e, u + 60, v - 10, v + 10, bg), f->yPx, 1e-3);
        EXPECT_NEAR(rowCentroid(e, v - 70, u - 10, u + 10, bg), f->xPx, 1e-3);
      }
    }
  }
}

TEST(SyntheticCamera, LcdPlusXStepMovesTheImageAlongCosSin) {
  const CameraModel cam;
  const LcdGeometry lcd;
  const double theta = 0.7;
  const CameraPose pose =
      poseMapping(cam, theta, {lcd.stripeCenterXUm(1920), lcd.rowCenterYUm(512)}, cam.principalPoint());
  SyntheticCamera camera(cam, geometric());
  auto dotAt = [&](int col) {
    LcdImage img;
    img.rgb = cv::Mat(lcd.rows, lcd.columns, CV_8UC3, cv::Scalar::all(0));
    img.rgb.at<cv::Vec3b>(512, col) = cv::Vec3b(255, 255, 255);
    img.refXUm = (col + 0.5) * lcd.pitchHUm;
    img.refYUm = lcd.rowCenterYUm(512);
    return camera.render(img, pose, 1);
  };
  const auto a = dotAt(640), b = dotAt(641);
  ASSERT_TRUE(a.ok() && b.ok());
  const double stepPx = lcd.pitchHUm / cam.umPerPx();
  EXPECT_NEAR(b->xPx - a->xPx, stepPx * std::cos(theta), 1e-9);
  EXPECT_NEAR(b->yPx - a->yPx, stepPx * std::sin(theta), 1e-9);
  const double bg = 5.0 + 200 * 0.003;
  const Eigen::Vector2d d = imageCentroid(b->expectedDn, bg) - imageCentroid(a->expectedDn, bg);
  EXPECT_NEAR(d.x(), stepPx * std::cos(theta), 2e-3);
  EXPECT_NEAR(d.y(), stepPx * std::sin(theta), 2e-3);
  // The dot's image centroid is its true position shifted along LCD +X by the R/G/B weights:
  // stripes at −H/3, 0, +H/3 with weights 0.85, 1, 0.7 → (0.7 − 0.85)·H/3 / 2.55.
  const double shiftPx = (0.7 - 0.85) * lcd.stripePitchUm() / 2.55 / cam.umPerPx();
  const Eigen::Vector2d c = imageCentroid(a->expectedDn, bg);
  EXPECT_NEAR(c.x() - a->xPx, shiftPx * std::cos(theta), 3e-3);
  EXPECT_NEAR(c.y() - a->yPx, shiftPx * std::sin(theta), 3e-3);
}

TEST(SyntheticCamera, SameSeedGivesIdenticalFrameOtherSeedDiffers) {
  const CameraModel cam;
  const LcdGeometry lcd;
  TargetShot shot;
  shot.placement = {1000, 300};
  shot.thetaRad = -0.3;
  SyntheticCamera a(cam), b(cam);
  const auto f1 = a.renderShot(lcd, shot, 42), f2 = b.renderShot(lcd, shot, 42), f3 = a.renderShot(lcd, shot, 43);
  ASSERT_TRUE(f1.ok() && f2.ok() && f3.ok());
  EXPECT_EQ(cv::norm(f1->gray, f2->gray, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(f1->gray, f3->gray, cv::NORM_L1), 1000.0);
  EXPECT_EQ(f1->xPx, f3->xPx);
}

TEST(SyntheticCamera, RenderShotEqualsRenderOfTheRaster) {
  const CameraModel cam;
  const LcdGeometry lcd;
  TargetShot shot;
  shot.layout.pattern = TargetPattern::Checker;
  shot.placement = {1001, 301};
  shot.thetaRad = 1.0;
  shot.offsetUPx = 10.25;
  SyntheticCamera camera(cam);
  const auto f1 = camera.renderShot(lcd, shot, 5);
  const auto img = rasterizeTarget(lcd, shot.layout, shot.placement);
  const auto f2 = camera.render(*img, SyntheticCamera::shotPose(cam, lcd, shot), 5);
  ASSERT_TRUE(f1.ok() && f2.ok());
  EXPECT_EQ(cv::norm(f1->gray, f2->gray, cv::NORM_INF), 0.0);
  EXPECT_NEAR(f1->xPx, 319.5 + 10.25, 1e-9);
  EXPECT_NEAR(f1->yPx, 239.5, 1e-9);
  EXPECT_DOUBLE_EQ(f1->thetaRad, 1.0);
}

TEST(SyntheticCamera, SparseAndDenseIntegrationAgree) {
  // Black-on-white forces dense integration; its inverse (white-on-black, sparse path) must be
  // the complement: E_wob + E_bow = E_all-white + E_all-black (leak counted twice).
  const CameraModel cam;
  const LcdGeometry lcd;
  RenderSettings s = geometric();
  s.psfSigmaPx = 0.9;
  SyntheticCamera camera(cam, s);
  TargetShot shot;
  shot.placement = {2001, 400};
  shot.thetaRad = 0.35;
  shot.offsetUPx = 3.3;
  const auto wob = camera.renderShot(lcd, shot, 1);
  shot.layout.polarity = TargetPolarity::BlackOnWhite;
  const auto bow = camera.renderShot(lcd, shot, 1);
  LcdImage white, black;
  white.rgb = cv::Mat(lcd.rows, lcd.columns, CV_8UC3, cv::Scalar::all(255));
  black.rgb = cv::Mat(lcd.rows, lcd.columns, CV_8UC3, cv::Scalar::all(0));
  const auto w = camera.render(white, wob->pose, 1), b = camera.render(black, wob->pose, 1);
  ASSERT_TRUE(wob.ok() && bow.ok() && w.ok() && b.ok());
  cv::Mat lhs = wob->expectedDn + bow->expectedDn, rhs = w->expectedDn + b->expectedDn;
  EXPECT_LT(cv::norm(lhs, rhs, cv::NORM_INF), 1e-2);
}

TEST(SyntheticCamera, SaturatesAt255) {
  const CameraModel cam;
  RenderSettings s;
  s.gainDn = 5000;
  SyntheticCamera camera(cam, s);
  TargetShot shot;
  shot.placement = {1000, 300};
  const auto f = camera.renderShot(LcdGeometry{}, shot, 1);
  ASSERT_TRUE(f.ok());
  double mn, mx;
  cv::minMaxLoc(f->gray, &mn, &mx);
  EXPECT_EQ(mx, 255.0);
  EXPECT_GT(cv::countNonZero(f->gray == 255), 2000);
}

TEST(SyntheticCamera, MirrorFlipsTheImageAndTheta) {
  CameraModel cam;
  cam.mirror = true;
  SyntheticCamera camera(cam, geometric());
  TargetShot shot;
  shot.placement = {1000, 300};
  shot.thetaRad = 0.4;
  shot.offsetVPx = 20;
  const auto f = camera.renderShot(LcdGeometry{}, shot, 1);
  ASSERT_TRUE(f.ok());
  EXPECT_NEAR(f->yPx, 259.5, 1e-9);
  EXPECT_NEAR(f->thetaRad, -0.4, 1e-12);
}

TEST(SyntheticCamera, RejectsBadSettingsAndImages) {
  const CameraModel cam;
  RenderSettings s;
  s.supersample = 0;
  SyntheticCamera camera(cam, s);
  LcdImage img;
  img.rgb = cv::Mat(img.lcd.rows, img.lcd.columns, CV_8UC3, cv::Scalar::all(0));
  EXPECT_EQ(camera.render(img, {}, 1).error().code, OpticsErrc::BadRenderSettings);
  camera.setSettings({});
  EXPECT_TRUE(camera.render(img, {}, 1).ok());
  img.rgb = cv::Mat(10, 10, CV_8UC1);
  EXPECT_EQ(camera.render(img, {}, 1).error().code, OpticsErrc::BadLcdImage);
  EXPECT_EQ(camera.render(img, {std::nan(""), 0, 0}, 1).error().code, OpticsErrc::BadLcdImage);
  TargetShot shot;
  shot.placement = {-5, 0};
  EXPECT_EQ(camera.renderShot(LcdGeometry{}, shot, 1).error().code, TargetErrc::PlacementOutOfLcd);
}

TEST(SyntheticCamera, LineCentroidBiasIsSmallAtAnySubpixelPhase) {
  // The PSF acts before the pixel integration (on a blurGrid× finer grid) and samples are
  // box-filtered, so a narrow line's centroid follows its true position at every sub-pixel phase.
  const CameraModel cam;
  const LcdGeometry lcd;
  TargetShot shot;
  shot.layout.referenceElements.clear();
  shot.placement = {1921, 512};
  for (const auto& [grid, tolerance] : {std::pair{2, 0.016}, std::pair{4, 0.003}}) {
    RenderSettings s = geometric();
    s.blurGrid = grid;
    SyntheticCamera camera(cam, s);
    double worst = 0;
    for (int i = 0; i < 20; ++i) {
      shot.offsetUPx = i * 0.05;
      shot.offsetVPx = i * 0.037;
      const auto f = camera.renderShot(lcd, shot, 3);
      ASSERT_TRUE(f.ok());
      const double bg = 5.0 + 200 * 0.003;
      const int u = static_cast<int>(std::lround(f->xPx)), v = static_cast<int>(std::lround(f->yPx));
      worst = std::max({worst, std::abs(rowCentroid(f->expectedDn, v + 60, u - 10, u + 10, bg) - f->xPx),
                        std::abs(colCentroid(f->expectedDn, u - 70, v - 10, v + 10, bg) - f->yPx)});
    }
    EXPECT_LT(worst, tolerance) << "blurGrid " << grid;
    EXPECT_GT(worst, 0.0);
  }
}
