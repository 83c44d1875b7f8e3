#include "mtp/analysis/TransferFunction.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "mtp/analysis/PolynomialRoots.h"

namespace mtp {
namespace {

TEST(TransferFunction, EvaluatesDelayExactly) {
  const TransferFunction tf{{38620.0}, {1.0, 88.0, 0.0}, 1.0, 0.25};
  const double w = 140.0;
  const std::complex<double> s(0, w);
  const std::complex<double> ref = 38620.0 / (s * s + 88.0 * s) * std::exp(-0.25 * s);
  EXPECT_NEAR(std::abs(evaluate(tf, w) - ref), 0.0, 1e-14);
  // Continuous phase: −90° − atan(ω/88) − ωT, many turns below −180°.
  EXPECT_NEAR(continuousPhaseRad(tf, w), -std::numbers::pi / 2 - std::atan(w / 88.0) - 0.25 * w, 1e-12);
}

TEST(TransferFunction, ContinuousPhaseOfTripleIntegratorIsMinus270) {
  const TransferFunction tf{{1.0}, {1.0, 0.0, 0.0, 0.0}, 1.0, 0.0};
  EXPECT_NEAR(continuousPhaseRad(tf, 3.0), -1.5 * std::numbers::pi, 1e-12);
}

TEST(TransferFunction, LoopPiecesMatchTheirDefinitions) {
  const double w = 7.0;
  const std::complex<double> s(0, w);
  const PidParams pid;
  const std::complex<double> c = pid.kp + pid.ki / s + pid.kd * s / (pid.derivativeFilterTauS * s + 1.0);
  EXPECT_NEAR(std::abs(evaluate(pidTransferFunction(pid), w) - c), 0.0, 1e-9);
  const LeadLagParams ll;
  EXPECT_NEAR(std::abs(evaluate(leadLagTransferFunction(ll), w) - LeadLag(ll).continuousResponse(w)), 0.0, 1e-14);
  const TransferFunction loop =
      series(series(pidTransferFunction(pid), leadLagTransferFunction(ll)), plantTransferFunction(MotorParams{}));
  const std::complex<double> g = kLcamUmPerRad * 970.6 / (s * s + 88.0 * s);
  EXPECT_NEAR(std::abs(evaluate(loop, w) / (c * LeadLag(ll).continuousResponse(w) * g) - 1.0), 0.0, 1e-12);
}

TEST(PolynomialRoots, FindsKnownRoots) {
  // (s + 1)(s − 2)(s² + 4)·s = s⁵ − s⁴ + 2s³ − 4s² − 8s
  auto r = polynomialRoots({1.0, -1.0, 2.0, -4.0, -8.0, 0.0});
  ASSERT_EQ(r.size(), 5u);
  EXPECT_EQ(r[0], std::complex<double>(0.0, 0.0));
  double sumRe = 0, prodAbs = 1;
  for (std::size_t i = 1; i < r.size(); ++i) {
    sumRe += r[i].real();
    prodAbs *= std::abs(r[i]);
  }
  EXPECT_NEAR(sumRe, 1.0, 1e-12);
  EXPECT_NEAR(prodAbs, 8.0, 1e-10);
}

}  // namespace
}  // namespace mtp
