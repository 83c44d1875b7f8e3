// TrajectoryDigest / DecimatedRows: the trajectory report's one-pass statistics agree with a
// direct computation over every tick, and their memory stays bounded whatever the run's length.
#include "mtp/widgets/TrajectoryDigest.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "mtp/widgets/DecimatedRows.h"

namespace mtp {
namespace {

TEST(DecimatedRows, KeepsEvenlySpacedRowsWithinTwiceTheCapacity) {
  DecimatedRows<1> rows(100);
  for (int i = 0; i < 1'000'003; ++i) rows.add({static_cast<double>(i)});
  ASSERT_GE(rows.rows().size(), 100u);
  ASSERT_LT(rows.rows().size(), 200u);
  const double s = static_cast<double>(rows.stride());
  for (std::size_t i = 0; i < rows.rows().size(); ++i) EXPECT_EQ(rows.rows()[i][0], s * static_cast<double>(i));
  EXPECT_EQ(rows.seen(), 1'000'003u);
}

TEST(DecimatedRows, InitialStrideFromTheExpectedLength) {
  DecimatedRows<2> rows(10, 7);
  for (int i = 0; i < 70; ++i) rows.add({static_cast<double>(i), 0.0});
  EXPECT_EQ(rows.rows().size(), 10u);
  EXPECT_EQ(rows.column(0).back(), 63.0);
}

/// A circle of radius r (µm) traced at 1 kHz with the actual position lagging and noisy.
TickRecord circleTick(std::size_t i, std::mt19937& rng) {
  std::normal_distribution<double> noise(0.0, 0.3);
  const double t = 1e-3 * static_cast<double>(i);
  const double w = 1.0, r = 500.0;  // under one lap in 6 s
  TickRecord k;
  k.t_s = t;
  k.x.desired_um = r * std::cos(w * t);
  k.y.desired_um = r * std::sin(w * t);
  k.x.true_um = r * std::cos(w * (t - 0.002)) + noise(rng);
  k.y.true_um = r * std::sin(w * (t - 0.002)) + noise(rng);
  k.x.voltage_v = 0.1 * std::sin(w * t);
  k.x.predictor_error_um = noise(rng);
  k.y.predictor_error_um = noise(rng);
  return k;
}

double segmentDistance(double px, double py, double ax, double ay, double bx, double by) {
  const double ux = bx - ax, uy = by - ay, l2 = ux * ux + uy * uy;
  const double s = l2 > 0 ? std::clamp(((px - ax) * ux + (py - ay) * uy) / l2, 0.0, 1.0) : 0.0;
  return std::hypot(px - ax - s * ux, py - ay - s * uy);
}

TEST(TrajectoryDigest, MatchesADirectComputationOverEveryTick) {
  constexpr std::size_t n = 6000;
  std::mt19937 rng(20261222);
  std::vector<TickRecord> ticks;
  for (std::size_t i = 0; i < n; ++i) ticks.push_back(circleTick(i, rng));
  TrajectoryDigest::Options opt;
  opt.expectedTicks = n;
  opt.deviationSamples = 300;
  opt.window = 50;
  TrajectoryDigest d(opt);
  for (const auto& k : ticks) d.add(k);
  d.finish();

  ASSERT_EQ(d.ticks(), n);
  EXPECT_TRUE(d.truth());
  double sx = 0, maxX = 0, sp = 0;
  for (const auto& k : ticks) {
    const double e = k.x.true_um - k.x.desired_um;
    sx += e * e;
    maxX = std::max(maxX, std::abs(e));
    sp += k.x.predictor_error_um * k.x.predictor_error_um + k.y.predictor_error_um * k.y.predictor_error_um;
  }
  EXPECT_NEAR(d.followingX().rms(), std::sqrt(sx / n), 1e-9);
  EXPECT_NEAR(d.followingX().maxAbsOrNaN(), maxX, 1e-12);
  EXPECT_NEAR(d.predictorPlanarRms(), std::sqrt(sp / n), 1e-9);
  EXPECT_NEAR(d.predictorPlanarRms(), predictorErrorRmsUm(ticks), 1e-9);

  // Every deviation sample equals the distance from the whole polyline (the circle is traced
  // less than once, so the windowed search around the tick's own point finds the global minimum).
  const std::size_t stride = n / opt.deviationSamples;
  ASSERT_EQ(d.deviations().size(), (n + stride - 1) / stride);
  for (std::size_t s = 0; s < d.deviations().size(); ++s) {
    const auto& dev = d.deviations()[s];
    const TickRecord& k = ticks[s * stride];
    ASSERT_DOUBLE_EQ(dev.t_s, k.t_s);
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j + 1 < n; ++j) {
      best = std::min(best, segmentDistance(k.x.true_um, k.y.true_um, ticks[j].x.desired_um, ticks[j].y.desired_um,
                                            ticks[j + 1].x.desired_um, ticks[j + 1].y.desired_um));
    }
    ASSERT_NEAR(dev.dev_um, best, 1e-9) << "sample " << s;
  }

  // Velocity of the desired circle: |v| = r·w = 500 µm/s.
  for (const auto& row : d.velocity().rows()) ASSERT_NEAR(std::hypot(row[1], row[2]), 500.0, 0.5);
}

TEST(TrajectoryDigest, StaysBoundedWhenTheRunIsFarLongerThanExpected) {
  std::mt19937 rng(7);
  TrajectoryDigest::Options opt;
  opt.expectedTicks = 10;  // the file said 10 ticks (still being written); a million arrive
  opt.plotPoints = 500;
  opt.deviationSamples = 1000;
  TrajectoryDigest d(opt);
  for (std::size_t i = 0; i < 1'000'000; ++i) d.add(circleTick(i, rng));
  d.finish();
  EXPECT_LT(d.samples().rows().size(), 2 * opt.plotPoints);
  EXPECT_LT(d.velocity().rows().size(), 2 * opt.plotPoints);
  EXPECT_LT(d.predictorError().rows().size(), 2 * opt.plotPoints);
  EXPECT_LT(d.deviations().size(), 2 * opt.deviationSamples);
  EXPECT_GE(d.deviations().size(), opt.deviationSamples / 2);
  EXPECT_EQ(d.ticks(), 1'000'000u);
}

TEST(TrajectoryDigest, HoldRunMeasuresAgainstTheSinglePoint) {
  TrajectoryDigest::Options opt;
  opt.expectedTicks = 100;
  opt.deviationSamples = 10;
  TrajectoryDigest d(opt);
  for (int i = 0; i < 100; ++i) {
    TickRecord k;
    k.t_s = 1e-3 * i;
    k.x.desired_um = 10;
    k.y.desired_um = 20;
    k.x.measured_um = 13;  // no truth: the vision measurement is the actual position
    k.y.measured_um = 24;
    d.add(k);
  }
  d.finish();
  EXPECT_FALSE(d.truth());
  ASSERT_EQ(d.deviations().size(), 10u);
  for (const auto& dev : d.deviations()) EXPECT_DOUBLE_EQ(dev.dev_um, 5.0);
  EXPECT_TRUE(std::isnan(d.predictorPlanarRms()));
  EXPECT_EQ(d.predictorX().n, 0u);
}

}  // namespace
}  // namespace mtp
