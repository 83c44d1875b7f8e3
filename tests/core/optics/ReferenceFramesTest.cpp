// Our renderer against the independent reference renderer of ../shared/data/estimation: for the
// same setup and "params", the ground truth must agree exactly and the frames must differ only by
// noise (pixel differences explained by read/shot/mura noise, same background level and σ, same
// line widths and dot spacing).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "mtp/optics/SyntheticCamera.h"

using namespace mtp;

namespace {

struct Case {
  const char* folder;
  const char* name;
};

nlohmann::json readJson(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

/// What `mtp render` does with a POSE.json built from the reference's "params".
struct Rendered {
  RenderedFrame frame;
  RenderSettings settings;
};

Rendered renderFromParams(const nlohmann::json& p) {
  CameraModel cam;
  cam.width = p["image_w"];
  cam.height = p["image_h"];
  cam.pixelUm = p["ccd_pixel_um"];
  cam.invMagnification = p["inv_magnification"];
  LcdGeometry lcd;
  lcd.pitchHUm = p["lcd_pitch_h_um"];
  lcd.pitchVUm = p["lcd_pitch_v_um"];
  lcd.stripeFill = p["stripe_fill"];
  lcd.rowFill = p["row_fill"];
  RenderSettings s;
  s.supersample = p["supersample"];
  s.psfSigmaPx = p["psf_sigma_px"];
  s.gainDn = p["gain_dn"];
  s.blackDn = p["black_dn"];
  s.readNoiseDn = p["read_noise_dn"];
  s.shotDnPerE = p["shot_dn_per_e"];
  for (int k = 0; k < 3; ++k) s.stripeWeights[k] = p["stripe_weights"][k];
  s.blackLeak = p["black_leak"];
  s.vignetting = p["vignetting"];
  s.prnu = p["prnu"];
  s.prnuSeed = p["prnu_seed"];
  s.lcdMura = p["lcd_mura"];
  TargetShot shot;
  shot.layout.pattern = p["pattern"] == "checker" ? TargetPattern::Checker : TargetPattern::Crosshair;
  if (shot.layout.pattern == TargetPattern::Checker || !p["ref_elements"].get<bool>())
    shot.layout.referenceElements.clear();  // the data set's checker setup has no dots
  shot.placement = {p["stripe_index"], p["row_index"]};
  shot.thetaRad = p["theta_rad"];
  shot.offsetUPx = p["offset_u_px"];
  shot.offsetVPx = p["offset_v_px"];
  SyntheticCamera camera(cam, s);
  auto f = camera.renderShot(lcd, shot, p["seed"].get<std::uint64_t>());
  EXPECT_TRUE(f.ok());
  return {std::move(f).value(), s};
}

double bilinear(const cv::Mat& img, double u, double v) {
  const int u0 = static_cast<int>(std::floor(u)), v0 = static_cast<int>(std::floor(v));
  if (u0 < 0 || v0 < 0 || u0 + 1 >= img.cols || v0 + 1 >= img.rows) return std::nan("");
  const double fu = u - u0, fv = v - v0;
  auto at = [&](int x, int y) { return static_cast<double>(img.at<uchar>(y, x)); };
  return at(u0, v0) * (1 - fu) * (1 - fv) + at(u0 + 1, v0) * fu * (1 - fv) + at(u0, v0 + 1) * (1 - fu) * fv +
         at(u0 + 1, v0 + 1) * fu * fv;
}

/// RMS width (px) of the profile across a line through (x, y) with direction `along`, averaged
/// over 15…60 px from the intersection.
double lineWidth(const cv::Mat& img, double x, double y, const Eigen::Vector2d& along) {
  const Eigen::Vector2d across(-along.y(), along.x());
  std::vector<double> prof;
  for (double d = -8; d <= 8.001; d += 0.25) {
    double sum = 0;
    int n = 0;
    for (double s = 15; s < 60; s += 0.5) {
      const Eigen::Vector2d q = Eigen::Vector2d(x, y) + s * along + d * across;
      const double val = bilinear(img, q.x(), q.y());
      if (!std::isnan(val)) sum += val, ++n;
    }
    prof.push_back(n ? sum / n : 0);
  }
  const double bg = (prof.front() + prof.back()) / 2, peak = *std::max_element(prof.begin(), prof.end()) - bg;
  double w = 0, wd = 0, wdd = 0;
  for (std::size_t i = 0; i < prof.size(); ++i) {
    const double d = -8 + 0.25 * i, p = prof[i] - bg;
    if (p < 0.05 * peak) continue;
    w += p, wd += p * d, wdd += p * d * d;
  }
  return std::sqrt(wdd / w - (wd / w) * (wd / w));
}

/// Centroid of a reference dot near (u, v) (pixels 20 DN above the median).
Eigen::Vector2d dotCentroid(const cv::Mat& img, double u, double v) {
  const int u0 = static_cast<int>(std::lround(u)), v0 = static_cast<int>(std::lround(v));
  double s = 0, su = 0, sv = 0;
  for (int y = v0 - 6; y <= v0 + 6; ++y)
    for (int x = u0 - 6; x <= u0 + 6; ++x) {
      const double w = std::max(0.0, img.at<uchar>(y, x) - 30.0);
      s += w, su += w * x, sv += w * y;
    }
  return {su / s, sv / s};
}

void backgroundStats(const cv::Mat& img, double& mean, double& sd) {
  double s = 0, ss = 0;
  int n = 0;
  for (const cv::Rect r : {cv::Rect(10, 10, 30, 30), cv::Rect(img.cols - 40, 10, 30, 30),
                           cv::Rect(10, img.rows - 40, 30, 30), cv::Rect(img.cols - 40, img.rows - 40, 30, 30)}) {
    if (cv::mean(img(r))[0] > 30) continue;  // a lit checker quadrant
    for (int y = r.y; y < r.y + r.height; ++y)
      for (int x = r.x; x < r.x + r.width; ++x) {
        const double v = img.at<uchar>(y, x);
        s += v, ss += v * v, ++n;
      }
  }
  mean = s / n;
  sd = std::sqrt(ss / n - mean * mean);
}

}  // namespace

TEST(ReferenceFrames, TruthAgreesExactlyAndFramesDifferOnlyByNoise) {
  const std::string root = std::string(MTP_SHARED_DIR) + "/data/estimation/";
  for (const Case c :
       {Case{"crosshair", "crosshair_000"}, Case{"crosshair", "crosshair_001"}, Case{"crosshair", "crosshair_002"},
        Case{"checker", "checker_000"}, Case{"checker", "checker_001"}}) {
    SCOPED_TRACE(c.name);
    const std::string base = root + c.folder + "/" + c.name;
    const nlohmann::json truth = readJson(base + ".json");
    const cv::Mat ref = cv::imread(base + ".png", cv::IMREAD_GRAYSCALE);
    ASSERT_FALSE(ref.empty());
    const Rendered r = renderFromParams(truth["params"]);
    const cv::Mat& mine = r.frame.gray;
    ASSERT_EQ(mine.size(), ref.size());

    // Ground truth: exact.
    EXPECT_NEAR(r.frame.xPx, truth["x_px"].get<double>(), 1e-9);
    EXPECT_NEAR(r.frame.yPx, truth["y_px"].get<double>(), 1e-9);
    EXPECT_NEAR(r.frame.thetaRad, truth["theta_rad"].get<double>(), 1e-9);
    EXPECT_NEAR(r.frame.pose.tXUm, truth["camera_T_um"][0].get<double>(), 1e-6);
    EXPECT_NEAR(r.frame.pose.tYUm, truth["camera_T_um"][1].get<double>(), 1e-6);

    // Background level and noise.
    double mRef, sRef, mMine, sMine;
    backgroundStats(ref, mRef, sRef);
    backgroundStats(mine, mMine, sMine);
    EXPECT_NEAR(mMine, mRef, 0.3);
    EXPECT_NEAR(sMine / sRef, 1.0, 0.1);

    // Near the target, pixel differences are explained by independent noise of both renderers.
    const RenderSettings& s = r.settings;
    double d2 = 0, var = 0, dsum = 0;
    int n = 0;
    for (int y = 0; y < ref.rows; ++y)
      for (int x = 0; x < ref.cols; ++x) {
        const double a = ref.at<uchar>(y, x), b = mine.at<uchar>(y, x);
        if ((a < 30 && b < 30) || (a == 255 && b == 255)) continue;
        const double sig = std::max(a - s.blackDn, 0.0);
        var += 2 * (s.readNoiseDn * s.readNoiseDn + s.shotDnPerE * sig + std::pow(s.lcdMura * sig, 2) + 1.0 / 12);
        d2 += (a - b) * (a - b), dsum += a - b, ++n;
      }
    ASSERT_GT(n, 1000);
    EXPECT_LT(std::abs(dsum / n), 1.0);                       // no systematic level difference, DN
    EXPECT_LT(std::sqrt(d2 / n), 1.15 * std::sqrt(var / n));  // no more than noise

    if (truth["pattern"] == "crosshair") {
      const double th = r.frame.thetaRad, x = r.frame.xPx, y = r.frame.yPx;
      const Eigen::Vector2d ex(std::cos(th), std::sin(th)), ey(-std::sin(th), std::cos(th));
      for (const Eigen::Vector2d& along : {ey, Eigen::Vector2d(-ey), ex, Eigen::Vector2d(-ex)})
        EXPECT_NEAR(lineWidth(mine, x, y, along) / lineWidth(ref, x, y, along), 1.0, 0.04);
      // Dots (−3,−3), (+3,−3), (−4,+4), (+4,+4): pixel centres relative to the stripe centre.
      const double px = 294.0 / truth["lcd_um_per_ccd_px"].get<double>();  // LCD pixel in image px
      const int k = truth["params"]["stripe_index"].get<int>() % 3;
      std::vector<Eigen::Vector2d> dr, dm;
      for (const auto& d : {std::array<int, 2>{-3, -3}, {3, -3}, {-4, 4}, {4, 4}}) {
        const Eigen::Vector2d p = Eigen::Vector2d(x, y) + ((d[0] * 3 + 1.5 - (k + 0.5)) * px / 3) * ex + d[1] * px * ey;
        dr.push_back(dotCentroid(ref, p.x(), p.y()));
        dm.push_back(dotCentroid(mine, p.x(), p.y()));
      }
      EXPECT_NEAR((dm[1] - dm[0]).norm(), (dr[1] - dr[0]).norm(), 0.15);  // dX1 = 6 pixels
      EXPECT_NEAR((dm[3] - dm[2]).norm(), (dr[3] - dr[2]).norm(), 0.15);  // dX2 = 8 pixels
      EXPECT_NEAR((dm[1] - dm[0]).norm(), 6 * px, 0.15);
    }
  }
}
