#include "../../../core/vision/StandardNormal.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

namespace mtp::detail {
namespace {

TEST(StandardNormal, MatchesErfcAndExpOnADenseGrid) {
  double worstCdf = 0, worstPdf = 0;
  for (double x = -10; x <= 10; x += 1.0 / 997) {  // off the table's nodes
    double c, p;
    StandardNormal::eval(x, c, p);
    worstCdf = std::max(worstCdf, std::abs(c - 0.5 * std::erfc(-x / std::numbers::sqrt2)));
    worstPdf = std::max(worstPdf, std::abs(p - std::exp(-0.5 * x * x) / std::sqrt(2 * std::numbers::pi)));
  }
  EXPECT_LT(worstCdf, 4e-9);
  EXPECT_LT(worstPdf, 4e-9);
  EXPECT_GT(worstCdf, 0);  // interpolated, not the library call
}

TEST(StandardNormal, TailsNodesAndNaN) {
  EXPECT_EQ(StandardNormal::cdf(-50), 0.0);
  EXPECT_EQ(StandardNormal::cdf(50), 1.0);
  EXPECT_EQ(StandardNormal::pdf(-50), 0.0);
  EXPECT_EQ(StandardNormal::pdf(50), 0.0);
  EXPECT_EQ(StandardNormal::cdf(std::numeric_limits<double>::infinity()), 1.0);
  EXPECT_EQ(StandardNormal::cdf(-std::numeric_limits<double>::infinity()), 0.0);
  EXPECT_NEAR(StandardNormal::cdf(0), 0.5, 1e-15);  // a node: exact
  EXPECT_NEAR(StandardNormal::pdf(0), 1 / std::sqrt(2 * std::numbers::pi), 1e-15);
  EXPECT_TRUE(std::isnan(StandardNormal::cdf(std::numeric_limits<double>::quiet_NaN())));
  EXPECT_TRUE(std::isnan(StandardNormal::pdf(std::numeric_limits<double>::quiet_NaN())));
}

}  // namespace
}  // namespace mtp::detail
