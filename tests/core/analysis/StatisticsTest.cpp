#include "mtp/analysis/AnalysisErrc.h"
#include "mtp/analysis/Statistics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace mtp {
namespace {

TEST(Statistics, DescribesSampleWithUnbiasedSigmaAndSixSigmaResolution) {
  const std::vector<double> x{1, 2, 3, 4, 5};
  auto s = describeSample(x);
  ASSERT_TRUE(s.ok());
  EXPECT_DOUBLE_EQ(s->mean, 3.0);
  EXPECT_NEAR(s->stddev, std::sqrt(2.5), 1e-12);
  EXPECT_NEAR(s->resolution, 6 * std::sqrt(2.5), 1e-12);
  EXPECT_EQ(s->min, 1);
  EXPECT_EQ(s->max, 5);
}

TEST(Statistics, RejectsTooFewOrNonFiniteSamples) {
  EXPECT_EQ(describeSample(std::vector<double>{1.0}).error().code, AnalysisErrc::TooFewSamples);
  EXPECT_EQ(describeSample(std::vector<double>{1.0, NAN}).error().code, AnalysisErrc::NotFinite);
  EXPECT_EQ(normalProbabilityPlot(std::vector<double>{2, 2, 2, 2}).error().code, AnalysisErrc::ConstantSample);
  EXPECT_EQ(linearRegression(std::vector<double>{1, 1}, std::vector<double>{1, 2}).error().code,
            AnalysisErrc::ConstantSample);
}

TEST(Statistics, NormalQuantileMatchesKnownValues) {
  EXPECT_NEAR(normalQuantile(0.5), 0.0, 1e-12);
  EXPECT_NEAR(normalQuantile(0.975), 1.959963984540054, 1e-10);
  EXPECT_NEAR(normalQuantile(0.0013498980316301), -3.0, 1e-9);
  EXPECT_NEAR(normalQuantile(1 - 1e-9), 5.997807015, 1e-7);
}

TEST(Statistics, NormalProbabilityPlotIsStraightForNormalAndBentForSkewedData) {
  std::mt19937 rng(7);
  std::normal_distribution<double> nd(10, 2);
  std::exponential_distribution<double> ed(1.0);
  std::vector<double> normal(100), skewed(100);
  for (auto& v : normal) v = nd(rng);
  for (auto& v : skewed) v = std::pow(ed(rng), 2);
  auto pn = normalProbabilityPlot(normal);
  auto ps = normalProbabilityPlot(skewed);
  ASSERT_TRUE(pn.ok() && ps.ok());
  EXPECT_GT(pn->correlation, 0.98);  // dissertation Fig 4.15: 0.996 / 0.997
  EXPECT_LT(ps->correlation, 0.9);
  EXPECT_TRUE(std::is_sorted(pn->sorted.begin(), pn->sorted.end()));
  EXPECT_LT(pn->z.front(), -2.0);
}

TEST(Statistics, RegressionRecoversLineAndMaximumDeviation) {
  // Table 4.2 of the dissertation: known 0…882 µm in 98 µm steps, CCD µm measured.
  const std::vector<double> known{0, 98, 196, 294, 392, 490, 588, 686, 784, 882};
  const std::vector<double> meas{0.00, 100.56, 192.86, 292.71, 392.45, 485.89, 585.34, 685.57, 778.62, 877.55};
  auto r = linearRegression(known, meas);
  ASSERT_TRUE(r.ok());
  EXPECT_NEAR(r->slopeThroughOrigin, 0.99439, 2e-3);
  EXPECT_GT(r->r, 0.9999);
  EXPECT_NEAR(r->maxDeviation, 784 - 778.62, 1e-9);  // step 8
  std::vector<double> exact(known.size());
  for (std::size_t i = 0; i < known.size(); ++i) exact[i] = 3 + 2 * known[i];
  auto e = linearRegression(known, exact);
  EXPECT_NEAR(e->slope, 2.0, 1e-12);
  EXPECT_NEAR(e->intercept, 3.0, 1e-9);
  EXPECT_NEAR(e->r, 1.0, 1e-12);
}

}  // namespace
}  // namespace mtp
