#include "mtp/analysis/StepMetrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "mtp/control/AxisPlant.h"

namespace mtp {
namespace {

// Closed loop of eq. 6.5: X/X_ref = ω_n²/(s² + 2ζω_n s + ω_n²) with ω_n² = K·c·β, 2ζω_n = α.
struct SecondOrder {
  double wn, zeta;
  double at(double t) const {
    const double wd = wn * std::sqrt(1 - zeta * zeta);
    return 1.0 - std::exp(-zeta * wn * t) * (std::cos(wd * t) + zeta / std::sqrt(1 - zeta * zeta) * std::sin(wd * t));
  }
};

TEST(StepMetrics, MatchSecondOrderClosedForm) {
  const SecondOrder so{196.5, 0.224};
  const double dt = 1e-5;
  std::vector<double> y;
  for (int n = 0; n <= 20000; ++n) y.push_back(so.at(n * dt));
  const StepMetrics m = computeStepMetrics(y, dt, 1.0);
  const double wd = so.wn * std::sqrt(1 - so.zeta * so.zeta);
  EXPECT_NEAR(m.peakTimeS, std::numbers::pi / wd, 2 * dt);
  EXPECT_NEAR(m.overshootPercent, 100.0 * std::exp(-std::numbers::pi * so.zeta / std::sqrt(1 - so.zeta * so.zeta)),
              1e-4);
  EXPECT_NEAR(m.finalValue, 1.0, 1e-3);
  // 2 % settling lies below the envelope bound −ln(0.02·√(1−ζ²))/(ζω_n).
  EXPECT_LT(m.settlingTimeS, -std::log(0.02 * std::sqrt(1 - so.zeta * so.zeta)) / (so.zeta * so.wn));
  EXPECT_GT(m.riseTimeS, 0.0);
}

TEST(StepMetrics, ProportionalLoopOnPlantFollowsEq65) {
  // The continuous default plant under P control (K = 1 V/µm), sampled fast enough (10 µs) that the
  // loop is effectively continuous: response ≈ closed form of eq. 6.5 / 6.8.
  AxisPlantParams p;
  p.model.kind = PlantModelKind::Continuous;
  p.dtS = 1e-5;
  p.saturationV = 1e9;
  AxisPlant plant(p);
  const double k = 1.0, ref = 1.0;
  const double wn2 = k * kLcamUmPerRad * p.model.motor.betaRadPerS2PerV;
  const SecondOrder so{std::sqrt(wn2), p.model.motor.alphaPerS / (2.0 * std::sqrt(wn2))};
  std::vector<double> y{0.0};
  double maxErr = 0;
  for (int n = 1; n <= 10000; ++n) {
    y.push_back(plant.step(k * (ref - plant.positionUm())));
    maxErr = std::max(maxErr, std::abs(y.back() - so.at(n * p.dtS)));
  }
  EXPECT_LT(maxErr, 5e-3);
  const StepMetrics m = computeStepMetrics(y, p.dtS, ref);
  EXPECT_NEAR(m.overshootPercent, 100.0 * std::exp(-std::numbers::pi * so.zeta / std::sqrt(1 - so.zeta * so.zeta)),
              0.5);
}

TEST(StepMetrics, UnsettledRecordReportsNaN) {
  std::vector<double> y{0.0, 0.5, 1.5, 0.5, 1.5};
  EXPECT_TRUE(std::isnan(computeStepMetrics(y, 0.1, 1.0).settlingTimeS));
  EXPECT_TRUE(std::isnan(computeStepMetrics(y, 0.1, 0.0).riseTimeS));
}

}  // namespace
}  // namespace mtp
