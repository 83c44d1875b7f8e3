#include "mtp/analysis/AnalysisErrc.h"
#include "mtp/analysis/Margins.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace mtp {
namespace {

// References for L = K·38620/(s² + 88s)·e^{−sT} from tests/core/analysis/margins_reference.py
// (closed-form gain crossover, bisection on the closed-form phase; pure Python, independent of this code).
struct Case {
  double k, t, wgc, pm, wpc, gm;  // wpc/gm NaN = none
};
const double kNone = std::nan("");
const Case kCases[] = {
    {1.0, 0.0, 186.9267663, 25.20977124, kNone, kNone},
    {1.0, 0.25, 186.9267663, -132.3189256, 6.010408551, -37.24829976},
    {0.05, 0.02, 21.32589617, 51.93990179, 51.89756678, 8.773200019},
    {0.01, 0.25, 4.383202482, 24.36375353, 6.010408551, 2.751700238},
};

TEST(Margins, MatchIndependentReferenceForDissertationPlant) {
  for (const Case& c : kCases) {
    const Result<Margins> r = computeMargins({{38620.0}, {1.0, 88.0, 0.0}, c.k, c.t});
    ASSERT_TRUE(r.ok());
    SCOPED_TRACE(testing::Message() << "K=" << c.k << " T=" << c.t);
    ASSERT_TRUE(r->gainCrossoverRadS && r->phaseMarginDeg);
    // Issue tolerances are 0.1 % / 0.05° / 0.05 dB; the implementation is far tighter.
    EXPECT_NEAR(*r->gainCrossoverRadS, c.wgc, 1e-6 * c.wgc);
    EXPECT_NEAR(*r->phaseMarginDeg, c.pm, 1e-5);
    if (std::isnan(c.wpc)) {
      EXPECT_FALSE(r->phaseCrossoverRadS.has_value());
      EXPECT_FALSE(r->gainMarginDb.has_value());
    } else {
      ASSERT_TRUE(r->phaseCrossoverRadS && r->gainMarginDb);
      EXPECT_NEAR(*r->phaseCrossoverRadS, c.wpc, 1e-6 * c.wpc);
      EXPECT_NEAR(*r->gainMarginDb, c.gm, 1e-5);
    }
  }
}

TEST(Margins, IntegratorWithDelayHasClosedFormMargins) {
  // L = 10/s·e^{−0.01s}: ω_gc = 10, PM = 90° − 0.1 rad; ω_pc = π/(2T), GM = −20log10(10/ω_pc).
  const Result<Margins> r = computeMargins({{1.0}, {1.0, 0.0}, 10.0, 0.01});
  ASSERT_TRUE(r.ok());
  EXPECT_NEAR(*r->gainCrossoverRadS, 10.0, 1e-8);
  EXPECT_NEAR(*r->phaseMarginDeg, 90.0 - 0.1 * 180.0 / std::numbers::pi, 1e-6);
  const double wpc = std::numbers::pi / 2.0 / 0.01;
  EXPECT_NEAR(*r->phaseCrossoverRadS, wpc, 1e-6);
  EXPECT_NEAR(*r->gainMarginDb, -20.0 * std::log10(10.0 / wpc), 1e-6);
}

TEST(Margins, ThirdOrderWithoutDelayFindsPhaseCrossover) {
  // L = K/(s+1)³: phase −180° at ω = √3, |L| = K/8 there → GM = 20log10(8/K).
  const Result<Margins> r = computeMargins({{1.0}, {1.0, 3.0, 3.0, 1.0}, 4.0, 0.0});
  ASSERT_TRUE(r.ok());
  EXPECT_NEAR(*r->phaseCrossoverRadS, std::sqrt(3.0), 1e-8);
  EXPECT_NEAR(*r->gainMarginDb, 20.0 * std::log10(2.0), 1e-8);
  // |L| = 1 at ω = sqrt(4^(2/3) − 1).
  EXPECT_NEAR(*r->gainCrossoverRadS, std::sqrt(std::pow(4.0, 2.0 / 3.0) - 1.0), 1e-8);
}

TEST(Margins, NoGainCrossoverWhenLoopGainIsBelowOne) {
  const Result<Margins> r = computeMargins({{1.0}, {1.0, 1.0}, 0.5, 0.0});
  ASSERT_TRUE(r.ok());
  EXPECT_FALSE(r->gainCrossoverRadS.has_value());
  EXPECT_FALSE(r->phaseMarginDeg.has_value());
  EXPECT_FALSE(r->phaseCrossoverRadS.has_value());
}

TEST(Margins, RejectsInvalidTransferFunctions) {
  EXPECT_EQ(computeMargins({{1.0}, {0.0, 0.0}, 1.0, 0.0}).error().code, AnalysisErrc::BadTransferFunction);
  EXPECT_EQ(computeMargins({{1.0}, {}, 1.0, 0.0}).error().code, AnalysisErrc::BadTransferFunction);
  EXPECT_EQ(computeMargins({{1.0}, {1.0, 1.0}, 1.0, -0.1}).error().code, AnalysisErrc::BadTransferFunction);
  EXPECT_EQ(computeMargins({{std::nan("")}, {1.0, 1.0}, 1.0, 0.0}).error().code, AnalysisErrc::BadTransferFunction);
  EXPECT_TRUE(computeMargins({{0.0, 2.0}, {0.0, 1.0, 1.0}, 1.0, 0.0}).ok());  // leading zeros trimmed
}

}  // namespace
}  // namespace mtp
