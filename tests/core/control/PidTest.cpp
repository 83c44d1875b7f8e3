#include "mtp/control/Pid.h"

#include <gtest/gtest.h>

#include <cmath>

namespace mtp {
namespace {

TEST(Pid, StandardFormMinutesConvertsToParallelGains) {
  const PidParams p = PidParams::fromStandardMinutes(5.0, 0.01, 0.05);
  EXPECT_DOUBLE_EQ(p.kp, 5.0);
  EXPECT_NEAR(p.ki, 5.0 / 0.6, 1e-12);
  EXPECT_NEAR(p.kd, 15.0, 1e-12);
  EXPECT_EQ(PidParams::fromStandardMinutes(5.0, 0.0, 0.0).ki, 0.0);
  EXPECT_EQ(PidParams{}, PidParams::fromStandardMinutes(5.0, 0.01, 0.05));
}

TEST(Pid, FollowsClosedFormOnKnownErrorSequence) {
  PidParams p;
  p.kp = 2.0;
  p.ki = 10.0;
  p.kd = 0.01;
  p.derivativeFilterTauS = 0.0;
  p.resetThreshold = 0.0;
  p.outputLimitV = 1e9;
  p.integratorLimitV = 1e9;
  p.dtS = 0.01;
  Pid pid(p);
  const double e[] = {1.0, 1.0, 0.5, -0.5, 0.0, 2.0};
  double sum = 0.0, last = 0.0;
  for (int n = 0; n < 6; ++n) {
    sum += e[n] * p.dtS;
    const double d = n == 0 ? 0.0 : (e[n] - last) / p.dtS;
    last = e[n];
    EXPECT_NEAR(pid.step(e[n]), 2.0 * e[n] + 10.0 * sum + 0.01 * d, 1e-12) << n;
    EXPECT_FALSE(pid.saturated());
  }
}

TEST(Pid, DerivativeFilterIsFirstOrderLowPass) {
  PidParams p;
  p.kp = 0.0;
  p.ki = 0.0;
  p.kd = 1.0;
  p.derivativeFilterTauS = 0.009;
  p.dtS = 0.001;
  Pid pid(p);
  pid.step(0.0);
  // A ramp e = n·h has raw derivative 1: the filtered value approaches 1 as 1 − (τ/(τ+h))^n.
  double out = 0;
  for (int n = 1; n <= 20; ++n) out = pid.step(n * 0.001);
  EXPECT_NEAR(out, 1.0 - std::pow(0.9, 20), 1e-12);
}

TEST(Pid, SaturatesAndStopsIntegratingWhileSaturated) {
  PidParams p;
  p.kp = 1.0;
  p.ki = 100.0;
  p.kd = 0.0;
  p.resetThreshold = 0.0;
  p.outputLimitV = 2.0;
  Pid pid(p);
  for (int n = 0; n < 1000; ++n) pid.step(1.5);
  EXPECT_TRUE(pid.saturated());
  EXPECT_DOUBLE_EQ(pid.output(), 2.0);
  // Integration stopped once saturated: kp·e + I reached 2 when I ≈ 0.5.
  EXPECT_LT(pid.integralV(), 0.61);
  // Reversing the error unwinds immediately instead of waiting for a wound-up integrator.
  EXPECT_LT(pid.step(-1.0), 0.0);
}

TEST(Pid, ResetThresholdClearsIntegralForLargeErrors) {
  PidParams p;
  p.kp = 0.0;
  p.kd = 0.0;
  p.ki = 1.0;
  p.resetThreshold = 40.0;
  Pid pid(p);
  for (int n = 0; n < 100; ++n) pid.step(10.0);
  EXPECT_NEAR(pid.integralV(), 1.0, 1e-9);
  pid.step(100.0);
  EXPECT_EQ(pid.integralV(), 0.0);
}

TEST(Pid, NonFiniteErrorHoldsOutput) {
  Pid pid;
  const double u = pid.step(0.1);
  EXPECT_EQ(pid.step(std::nan("")), u);
}

}  // namespace
}  // namespace mtp
