#include "mtp/vision/PerpendicularLineFit.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace mtp {
namespace {

// S(a0, a1, a2) of eq. 4.12 minimised over a0, a2 in closed form (eq. 4.24-4.25) for given a1.
double costAt(const std::vector<Eigen::Vector2d>& d1, const std::vector<Eigen::Vector2d>& d2, double a1) {
  LineSums s1, s2;
  for (auto& p : d1) s1.add(p.x(), p.y());
  for (auto& p : d2) s2.add(p.x(), p.y());
  const double a0 = (s1.sy - a1 * s1.sx) / s1.n, a2 = (s2.sy + s2.sx / a1) / s2.n;
  double s = 0;
  for (auto& p : d1) s += std::pow(p.y() - a0 - a1 * p.x(), 2);
  for (auto& p : d2) s += std::pow(p.y() - a2 + p.x() / a1, 2);
  return s;
}

struct Sets {
  std::vector<Eigen::Vector2d> d1, d2;
  LineSums s1, s2;
};

Sets makeSets(double a1, double a0, double a2, double noise, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0, noise);
  Sets s;
  for (int i = -50; i <= 50; ++i) {
    const double x = i * 2.0;
    s.d1.emplace_back(x, a0 + a1 * x + n(rng));
    const double x2 = 10 + i * 0.7;
    s.d2.emplace_back(x2, a2 - x2 / a1 + n(rng));
  }
  for (auto& p : s.d1) s.s1.add(p.x(), p.y());
  for (auto& p : s.d2) s.s2.add(p.x(), p.y());
  return s;
}

TEST(PerpendicularLineFit, ExactDataRecoversTheLines) {
  const Sets s = makeSets(0.8, 3.0, -5.0, 0.0, 1);
  const auto f = fitPerpendicularLines(s.s1, s.s2, 50, 1e-14);
  ASSERT_TRUE(f.converged);
  EXPECT_NEAR(f.a1, 0.8, 1e-10);
  EXPECT_NEAR(f.a0, 3.0, 1e-9);
  EXPECT_NEAR(f.a2, -5.0, 1e-9);
  // Intersection: a0 + a1 x = a2 − x/a1.
  const double x = (-5.0 - 3.0) / (0.8 + 1 / 0.8);
  EXPECT_NEAR(f.intersection().x(), x, 1e-9);
  EXPECT_NEAR(f.intersection().y(), 3.0 + 0.8 * x, 1e-9);
  EXPECT_NEAR(f.relativeTheta(), std::atan(1 / 0.8), 1e-10);  // eq. 4.30
}

TEST(PerpendicularLineFit, NewtonRootIsTheMinimumOfEquation4_12) {
  const Sets s = makeSets(-1.3, 12.0, 40.0, 0.3, 7);
  const auto f = fitPerpendicularLines(s.s1, s.s2, 50, 1e-14);
  ASSERT_TRUE(f.converged);
  EXPECT_NEAR(perpendicularFitF(s.s1, s.s2, f.a1), 0.0, 1e-6 * std::abs(s.s1.sxx));
  // Dense search of S over a1 around the root: nothing lower.
  const double best = costAt(s.d1, s.d2, f.a1);
  for (double da = -0.05; da <= 0.05; da += 0.0005)
    if (std::abs(da) > 1e-9) {
      EXPECT_GE(costAt(s.d1, s.d2, f.a1 + da), best - 1e-9);
    }
  // f' of eq. 4.27 is the derivative of f of eq. 4.26.
  const double h = 1e-6;
  const double num = (perpendicularFitF(s.s1, s.s2, f.a1 + h) - perpendicularFitF(s.s1, s.s2, f.a1 - h)) / (2 * h);
  EXPECT_NEAR(perpendicularFitDf(s.s1, s.s2, f.a1), num, 1e-4 * std::abs(num));
}

TEST(PerpendicularLineFit, FallsBackToGenericLinesWithoutConvergence) {
  const Sets s = makeSets(0.5, 1.0, 2.0, 0.2, 3);
  const auto f = fitPerpendicularLines(s.s1, s.s2, 0, 1e-14);  // k = 0 iterations: "No Success"
  EXPECT_FALSE(f.converged);
  ASSERT_TRUE(f.valid);
  const double x = (f.b2 - f.b1) / (f.m1 - f.m2);
  EXPECT_NEAR(f.intersection().x(), x, 1e-12);
  EXPECT_NEAR(f.m1, 0.5, 0.01);
}

TEST(PerpendicularLineFit, DegenerateDataIsNotValid) {
  LineSums empty, one;
  one.add(1, 1);
  const auto f = fitPerpendicularLines(empty, one, 10, 1e-12);
  EXPECT_FALSE(f.valid);
  EXPECT_FALSE(f.converged);
}

}  // namespace
}  // namespace mtp
