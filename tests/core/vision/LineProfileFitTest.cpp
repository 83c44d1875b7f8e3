// The matched per-bin line position of Method 1 (detail::matchedBandPoints) on a known synthetic
// line profile (box of width W ∗ Gaussian σ, sampled at pixel centres, background bg): a known
// offset of the line from the band's centre line is recovered; with read + shot noise its bin
// scatter is smaller than the band centroid's (the Fisher weighting μ'/v); a line on a pixel axis
// (too few sub-pixel phases) is refused so the caller keeps the centroid.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/core.hpp>

#include "../../../core/vision/EstimatorInternals.h"

namespace mtp {
namespace {

// Near-vertical line through o + s·n (n = t rotated +90°, t at angle theta), amplitude amp.
cv::Mat lineImage(double theta, double s, double amp, double read, double shot, std::uint64_t seed,
                  const Eigen::Vector2d& o) {
  const double w = 1.8, sigma = 0.8, bg = 12;
  cv::Mat img(200, 160, CV_8UC1);
  cv::RNG rng(seed);
  const Eigen::Vector2d t(std::cos(theta), std::sin(theta)), n(-t.y(), t.x());
  for (int v = 0; v < img.rows; ++v)
    for (int u = 0; u < img.cols; ++u) {
      const double d = n.dot(Eigen::Vector2d(u, v) - o) - s;
      const double g = 0.5 * (std::erf((d + w / 2) / (std::sqrt(2.0) * sigma)) - std::erf((d - w / 2) / (std::sqrt(2.0) * sigma)));
      const double mu = amp * g;
      const double dn = bg + mu + rng.gaussian(1.0) * std::sqrt(read * read + shot * mu);
      img.at<std::uint8_t>(v, u) = static_cast<std::uint8_t>(std::clamp(std::nearbyint(dn), 0.0, 255.0));
    }
  return img;
}

detail::BandLine band(double theta) {
  const Eigen::Vector2d t(std::cos(theta), std::sin(theta)), n(-t.y(), t.x());
  return {t, n, 0, 3.5, 0};
}

TEST(LineProfileFit, RecoversAKnownOffsetOfANoiselessLine) {
  const double theta = 1.5707963 + 0.013;  // steep line, slowly crossing the pixel phases
  const Eigen::Vector2d o(80.2, 99.6);
  for (double s : {0.0, 0.04, -0.07}) {
    const cv::Mat img = lineImage(theta, s, 200, 0, 0, 1, o);
    std::vector<detail::BinPoint> pts;
    detail::MatchedScratch scratch;
    ASSERT_TRUE(detail::matchedBandPoints(img, 12, 9, 0.25, o, band(theta), 4.0, pts, scratch));
    ASSERT_GE(pts.size(), 40u);
    double mean = 0;
    for (const auto& p : pts) mean += p.d;
    mean /= static_cast<double>(pts.size());
    // One Gauss-Newton step from s = 0 with the symmetrised profile (8-bit rounding included).
    EXPECT_NEAR(mean, s, 0.1 * std::abs(s) + 0.003) << "s " << s;
  }
}

TEST(LineProfileFit, ScattersLessThanTheBandCentroidUnderNoise) {
  const double theta = 1.5707963 - 0.021;
  const Eigen::Vector2d o(79.7, 100.3);
  double ssM = 0, ssC = 0;
  long nM = 0, nC = 0;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    const cv::Mat img = lineImage(theta, 0, 180, 3, 0.25, seed, o);
    std::vector<detail::BinPoint> pm, pc;
    detail::MatchedScratch scratch;
    ASSERT_TRUE(detail::matchedBandPoints(img, 12, 9, 0.25, o, band(theta), 4.0, pm, scratch));
    std::vector<detail::Bin> bins;
    detail::accumulateIntensityBand(img, 12, o, band(theta), 4.0, bins);
    detail::binPoints(bins, 2 * 3.5 * 4.0, pc);
    for (const auto& p : pm) { ssM += p.d * p.d; ++nM; }
    for (const auto& p : pc) { ssC += p.d * p.d; ++nC; }
  }
  ASSERT_GT(nM, 200);
  ASSERT_GT(nC, 200);
  const double sdM = std::sqrt(ssM / nM), sdC = std::sqrt(ssC / nC);
  std::cout << "bin scatter: matched " << sdM << " px, centroid " << sdC << " px\n";
  EXPECT_LT(sdM, 0.93 * sdC);
}

TEST(LineProfileFit, RefusesALineOnAPixelAxis) {
  const Eigen::Vector2d o(80.3, 100.0);
  const cv::Mat img = lineImage(1.5707963267948966, 0, 200, 0, 0, 1, o);
  std::vector<detail::BinPoint> pts;
  detail::MatchedScratch scratch;
  EXPECT_FALSE(detail::matchedBandPoints(img, 12, 9, 0.25, o, band(1.5707963267948966), 4.0, pts, scratch));
}

}  // namespace
}  // namespace mtp
