#include "mtp/vision/GaussianLogFit.h"
#include "mtp/vision/VisionErrc.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace mtp {
namespace {

TEST(GaussianLogFit, RecoversKnownParametersExactly) {
  std::vector<double> x, y;
  for (int i = 100; i <= 110; ++i) {
    x.push_back(i);
    y.push_back(80.0 * std::exp(-std::pow(i - 104.37, 2) / (2 * 1.6 * 1.6)));
  }
  auto g = fitGaussianLog(x, y);
  ASSERT_TRUE(g.ok());
  EXPECT_NEAR(g->mean, 104.37, 1e-9);
  EXPECT_NEAR(g->sigma, 1.6, 1e-9);
  EXPECT_NEAR(g->amplitude, 80.0, 1e-7);
}

TEST(GaussianLogFit, SkipsNonPositiveSamplesAndRejectsFlatOrConvexData) {
  std::vector<double> x{0, 1, 2, 3, 4}, y{0, 10, 30, 10, -2};
  auto g = fitGaussianLog(x, y);
  ASSERT_TRUE(g.ok());
  EXPECT_NEAR(g->mean, 2.0, 1e-12);
  EXPECT_EQ(fitGaussianLog(x, std::vector<double>{5, 5, 5, 5, 5}).error().code, VisionErrc::BadProfile);
  EXPECT_EQ(fitGaussianLog(x, std::vector<double>{30, 10, 5, 10, 30}).error().code, VisionErrc::BadProfile);
  EXPECT_EQ(fitGaussianLog(std::vector<double>{1, 2}, std::vector<double>{1, 2}).error().code, VisionErrc::BadProfile);
}

}  // namespace
}  // namespace mtp
