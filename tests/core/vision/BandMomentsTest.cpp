// The fast band moments of Method 1 (accumulateIntensityBand: integer run sums per image line)
// against the per-pixel reference (accumulateBand with weight I − background): same pixels, same
// totals, for steep and flat lines, with and without the exclusion interval, on a random frame.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/core.hpp>

#include "../../../core/vision/EstimatorInternals.h"

namespace mtp {
namespace {

struct Totals {
  double w = 0, wa = 0, wd = 0, wdd = 0;
  long count = 0;
};

Totals totals(const std::vector<detail::Bin>& bins) {
  Totals t;
  for (const auto& b : bins) {
    t.w += b.w;
    t.wa += b.wa;
    t.wd += b.wd;
    t.wdd += b.wdd;
    t.count += b.count;
  }
  return t;
}

TEST(BandMoments, RunSumsEqualThePerPixelSums) {
  cv::Mat img(240, 320, CV_8UC1);
  cv::RNG rng(7);
  rng.fill(img, cv::RNG::UNIFORM, 0, 256);
  const double bg = 11.5;
  const Eigen::Vector2d o(151.3, 117.8);
  int compared = 0;
  for (double theta : {0.0, 0.31, 0.785398, 1.2, 1.5707963, 2.4, -0.7}) {
    for (double exclusion : {0.0, 9.5}) {
      for (double c : {0.0, 0.37}) {
        const Eigen::Vector2d t(std::cos(theta), std::sin(theta)), n(-t.y(), t.x());
        const detail::BandLine L{t, n, c, 4.3, exclusion};
        std::vector<detail::Bin> ref, fast;
        detail::accumulateBand(img.cols, img.rows, o, L, 4.0, std::hypot(img.cols, img.rows) + 2, ref,
                               [&](int u, int v) { return img.ptr<std::uint8_t>(v)[u] - bg; });
        detail::accumulateIntensityBand(img, bg, o, L, 4.0, fast);
        const Totals a = totals(ref), b = totals(fast);
        ASSERT_GT(a.count, 1000);
        // Rounding at the band edges can move a pixel whose d is within 1e-12 of ±h: allow one.
        EXPECT_NEAR(static_cast<double>(b.count), static_cast<double>(a.count), 1.0) << theta << " " << exclusion;
        if (a.count != b.count) continue;
        EXPECT_NEAR(b.w, a.w, 1e-9 * std::abs(a.w) + 1e-6) << theta;
        EXPECT_NEAR(b.wa, a.wa, 1e-9 * std::abs(a.wa) + 1e-4) << theta;
        EXPECT_NEAR(b.wd, a.wd, 1e-9 * std::abs(a.wd) + 1e-4) << theta;
        EXPECT_NEAR(b.wdd, a.wdd, 1e-9 * std::abs(a.wdd) + 1e-4) << theta;
        ++compared;
      }
    }
  }
  EXPECT_GE(compared, 24);
}

TEST(BandMoments, SubsampledPassVisitsEveryStepthLine) {
  cv::Mat img(200, 200, CV_8UC1, cv::Scalar(10));
  const Eigen::Vector2d o(100, 100);
  const detail::BandLine L{Eigen::Vector2d(0, 1), Eigen::Vector2d(-1, 0), 0, 3.0, 0};  // vertical line u = 100
  std::vector<detail::Bin> full, sub;
  detail::accumulateIntensityBand(img, 0, o, L, 4.0, full, 1);
  detail::accumulateIntensityBand(img, 0, o, L, 16.0, sub, 4);
  EXPECT_EQ(totals(full).count, 200 * 7);
  EXPECT_EQ(totals(sub).count, 50 * 7);
  // Each bin holds ≈ binLen image lines' worth of pixels in both (same count per bin).
  int maxFull = 0, maxSub = 0;
  for (const auto& b : full) maxFull = std::max(maxFull, b.count);
  for (const auto& b : sub) maxSub = std::max(maxSub, b.count);
  EXPECT_EQ(maxFull, 4 * 7);
  EXPECT_EQ(maxSub, 4 * 7);
}

}  // namespace
}  // namespace mtp
