#include "mtp/control/LeadLag.h"

#include <gtest/gtest.h>

#include <cmath>

namespace mtp {
namespace {

double db(std::complex<double> h) { return 20.0 * std::log10(std::abs(h)); }

TEST(LeadLag, MinusThreeDbNearThreeRadPerSecond) {
  const LeadLag ll;
  // |LL(jω)|² = (1 + ω²T_d²)/(1 + ω²T_l²) = 1/2 → ω = 1/sqrt(T_l² − 2T_d²) = 3.3278 rad/s.
  const double w3 = 1.0 / std::sqrt(0.3005 * 0.3005 - 2.0 * 9.98e-4 * 9.98e-4);
  EXPECT_NEAR(w3, 3.3278, 1e-3);
  EXPECT_NEAR(db(ll.continuousResponse(w3)), -3.0103, 1e-3);
  EXPECT_NEAR(db(ll.discreteResponse(w3)), -3.0103, 2e-3);
}

TEST(LeadLag, BodePointsMatchClosedForm) {
  const LeadLag ll;
  for (double w : {0.1, 1.0, 10.0, 100.0, 1000.0}) {
    const double mag = std::sqrt((1 + w * w * 9.98e-4 * 9.98e-4) / (1 + w * w * 0.3005 * 0.3005));
    const double phase = std::atan(w * 9.98e-4) - std::atan(w * 0.3005);
    EXPECT_NEAR(std::abs(ll.continuousResponse(w)), mag, 1e-12) << w;
    EXPECT_NEAR(std::arg(ll.continuousResponse(w)), phase, 1e-12) << w;
    // Tustin maps ω_d to the continuous frequency (2/h)·tan(ωh/2).
    const double wc = 2.0 / 0.001 * std::tan(w * 0.001 / 2.0);
    EXPECT_NEAR(std::abs(ll.discreteResponse(w)), std::abs(ll.continuousResponse(wc)), 1e-9) << w;
  }
  EXPECT_NEAR(std::abs(ll.continuousResponse(0.0)), 1.0, 1e-15);
}

TEST(LeadLag, StepResponseFollowsFirstOrderLag) {
  LeadLagParams p;
  p.leadTimeS = 0.0;
  p.lagTimeS = 0.1;
  LeadLag ll(p);
  double y = 0;
  for (int n = 1; n <= 300; ++n) {
    y = ll.step(1.0);
    // Tustin (trapezoid) tracks the continuous response half a sample late.
    const double t = (n - 0.5) * 0.001;
    ASSERT_NEAR(y, 1.0 - std::exp(-t / 0.1), 1e-4) << n;
  }
  // Steady state is the DC gain; reset() puts it there.
  ll.reset(0.7);
  EXPECT_NEAR(ll.step(0.7), 0.7, 1e-12);
}

}  // namespace
}  // namespace mtp
