// Histogram statistics of a frame (measureFrame): background, the robust noise σ for thresholds
// and the interpolated σ for noise models, the bright level and the saturated fraction.
#include "mtp/vision/FrameStatistics.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>

namespace mtp {
namespace {

cv::Mat noisyBackground(double level, double sigma, std::uint64_t seed) {
  cv::Mat f(240, 320, CV_32F);
  cv::RNG rng(seed);
  rng.fill(f, cv::RNG::NORMAL, level, sigma);
  cv::Mat out;
  f.convertTo(out, CV_8U);  // rounds and clips to 0…255
  return out;
}

TEST(FrameStatistics, InterpolatedNoiseFollowsTheTrueSigmaBetweenIntegerLevels) {
  // σ of a rounded Gaussian is √(σ² + 1/12); the integer-quartile σ jumps between ~1.5 and ~3
  // for σ from 1.5 to 3.5 DN, the interpolated one must track it to a few %.
  int coarseOff = 0;
  for (double sigma : {1.5, 2.0, 2.5, 3.0, 3.5}) {
    const FrameStatistics s = measureFrame(noisyBackground(20.3, sigma, 7));
    const double expected = std::sqrt(sigma * sigma + 1.0 / 12);
    EXPECT_NEAR(s.noiseFine, expected, 0.06 * expected) << "sigma " << sigma;
    EXPECT_NEAR(s.background, 20.3, 0.51);
    coarseOff += std::abs(s.noise - expected) > 0.15 * expected;
  }
  EXPECT_GE(coarseOff, 2);  // what the interpolation is for
}

TEST(FrameStatistics, BrightLevelAndSaturationOfATarget) {
  cv::Mat f = noisyBackground(10, 2, 3);
  f(cv::Rect(0, 100, 320, 6)).setTo(255);  // a saturated line: 2.5 % of the pixels
  const FrameStatistics s = measureFrame(f);
  EXPECT_EQ(s.high, 255);
  EXPECT_NEAR(s.saturatedFraction, 6.0 / 240, 1e-3);
  EXPECT_NEAR(s.background, 10, 0.51);
  const FrameStatistics flat = measureFrame(cv::Mat(64, 64, CV_8U, cv::Scalar(40)));
  EXPECT_EQ(flat.background, 40);
  EXPECT_GE(flat.noiseFine, 0.3);  // floor: a noiseless frame still gets a usable σ
}

}  // namespace
}  // namespace mtp
