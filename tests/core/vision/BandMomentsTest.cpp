// The fast band moments of Method 1 (accumulateIntensityBand: integer run sums per image line)
// against the per-pixel reference (accumulateBand with weight I − background): same pixels, same
// totals, for steep and flat lines, with and without the exclusion interval, on a random frame.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/core.hpp>

#include "../../../core/vision/EstimatorInternals.h"

namespace mtp {
namespace {

using detail::BandLine;
using detail::Bin;

/// Reference, one pixel at a time: accumulates weight(u, v, a, d) of the pixels of the band |d| ≤ h into bins of
/// `binLen` along the line (the 2-D form of eq. 4.10: each bin gives the weighted centroid across the line).
template <typename WeightFn>
void accumulateBand(int cols, int rows, const Eigen::Vector2d& o, const BandLine& L, double binLen, double aMax,
                    std::vector<Bin>& bins, WeightFn&& weight) {
  const int nb = static_cast<int>(2 * aMax / binLen) + 2;
  bins.assign(nb, Bin{});
  const bool byRows = std::abs(L.n.x()) >= std::abs(L.n.y());
  const int outer = byRows ? rows : cols;
  const int innerMax = byRows ? cols - 1 : rows - 1;
  const double nIn = byRows ? L.n.x() : L.n.y();
  const double nOut = byRows ? L.n.y() : L.n.x();
  const double oIn = byRows ? o.x() : o.y();
  const double oOut = byRows ? o.y() : o.x();
  const double invBin = 1.0 / binLen;
  for (int k = 0; k < outer; ++k) {
    const double qo = k - oOut;
    const double m0 = (L.c - L.h - nOut * qo) / nIn, m1 = (L.c + L.h - nOut * qo) / nIn;
    int lo = static_cast<int>(std::ceil(std::min(m0, m1) + oIn));
    int hi = static_cast<int>(std::floor(std::max(m0, m1) + oIn));
    const bool clipped = lo < 1 || hi > innerMax - 1;
    lo = std::max(lo, 0);
    hi = std::min(hi, innerMax);
    if (lo > hi) continue;
    // d and a are affine in the inner index: step them instead of recomputing.
    const double qi0 = lo - oIn;
    const double qx0 = byRows ? qi0 : qo, qy0 = byRows ? qo : qi0;
    double d = L.n.x() * qx0 + L.n.y() * qy0 - L.c;
    double a = L.t.x() * qx0 + L.t.y() * qy0;
    const double dd = byRows ? L.n.x() : L.n.y(), da = byRows ? L.t.x() : L.t.y();
    for (int j = lo; j <= hi; ++j, d += dd, a += da) {
      if (std::abs(d) > L.h) continue;
      const int bi = static_cast<int>((a + aMax) * invBin);
      if (bi < 0 || bi >= nb) continue;
      Bin& b = bins[bi];
      b.clipped |= clipped;
      if (std::abs(a) < L.exclusion) continue;
      const double w = byRows ? weight(j, k) : weight(k, j);
      const double wd = w * d;
      b.w += w;
      b.wa += w * a;
      b.wd += wd;
      b.wdd += wd * d;
      ++b.count;
    }
  }
}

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
        accumulateBand(img.cols, img.rows, o, L, 4.0, std::hypot(img.cols, img.rows) + 2, ref,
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

TEST(BandMoments, OriginFarOutsideTheImageKeepsEveryPixelInTheBins) {
  // An early intersection far off the frame (the image fuzzer: a 160x120 JPEG) once put the bin
  // index of every run beyond the bins (heap overflow); the band itself still crosses the image.
  cv::Mat img(200, 200, CV_8UC1, cv::Scalar(10));
  const detail::BandLine L{Eigen::Vector2d(0, 1), Eigen::Vector2d(-1, 0), 0, 3.0, 0};  // vertical line u = 100
  for (const Eigen::Vector2d& o : {Eigen::Vector2d(100, -2000), Eigen::Vector2d(100, 1e7)}) {
    std::vector<detail::Bin> bins;
    detail::accumulateIntensityBand(img, 0, o, L, 4.0, bins, 1);
    EXPECT_EQ(totals(bins).count, 200 * 7) << o.transpose();
    EXPECT_DOUBLE_EQ(totals(bins).w, 200 * 7 * 10.0) << o.transpose();
  }
}

}  // namespace
}  // namespace mtp
