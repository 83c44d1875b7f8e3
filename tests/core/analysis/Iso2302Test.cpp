// ISO 230-2 quantities on synthetic deviations whose answers are worked out by hand.
#include "mtp/analysis/AnalysisErrc.h"
#include "mtp/analysis/Iso2302.h"
#include "mtp/analysis/Iso2302Cycle.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace mtp;

namespace {

/// Five approaches mean + {−2, −1, 0, 1, 2}·c: mean exactly `mean`, s = c·√2.5.
std::vector<double> five(double mean, double c) { return {mean - 2 * c, mean - c, mean, mean + c, mean + 2 * c}; }

/// Targets 0, 500, 1000 µm; x̄↑ = 1, 2, 0.5 (s↑ = 0.2·√2.5), x̄↓ = −1, 0, −0.5 (s↓ = 0.4·√2.5).
Iso2302Measurements worked() {
  Iso2302Measurements d;
  d.targetsUm = {1000, 0, 500};  // any order: sorted by the evaluation
  d.up = {five(0.5, 0.2), five(1.0, 0.2), five(2.0, 0.2)};
  d.down = {five(-0.5, 0.4), five(-1.0, 0.4), five(0.0, 0.4)};
  return d;
}

const double kSu = 0.2 * std::sqrt(2.5), kSd = 0.4 * std::sqrt(2.5);

}  // namespace

TEST(Iso2302, WorkedExampleGivesTheStandardsQuantities) {
  auto r = evaluateIso2302(worked());
  ASSERT_TRUE(r.ok()) << r.error().message;
  ASSERT_EQ(r->targets.size(), 3u);
  EXPECT_DOUBLE_EQ(r->targets[0].targetUm, 0);
  EXPECT_DOUBLE_EQ(r->targets[2].targetUm, 1000);
  EXPECT_EQ(r->repeats, 5);
  const Iso2302Target& t0 = r->targets[0];
  EXPECT_DOUBLE_EQ(t0.meanUp, 1.0);
  EXPECT_DOUBLE_EQ(t0.meanDown, -1.0);
  EXPECT_DOUBLE_EQ(t0.mean, 0.0);
  EXPECT_NEAR(t0.sUp, kSu, 1e-12);
  EXPECT_NEAR(t0.sDown, kSd, 1e-12);
  EXPECT_DOUBLE_EQ(t0.reversal, 2.0);
  EXPECT_NEAR(t0.repeat, 2 * kSu + 2 * kSd + 2.0, 1e-12);

  EXPECT_NEAR(r->eUp.value, 1.5, 1e-12);  // 2.0 − 0.5
  EXPECT_NEAR(r->eDown.value, 1.0, 1e-12);
  EXPECT_NEAR(r->e.value, 3.0, 1e-12);  // 2.0 − (−1.0)
  EXPECT_NEAR(r->m.value, 1.0, 1e-12);  // x̄_i = 0, 1, 0
  EXPECT_NEAR(r->rUp.value, 4 * kSu, 1e-12);
  EXPECT_NEAR(r->rDown.value, 4 * kSd, 1e-12);
  EXPECT_NEAR(r->r.value, 2 * kSu + 2 * kSd + 2.0, 1e-12);
  EXPECT_NEAR(r->b.value, 2.0, 1e-12);
  EXPECT_NEAR(r->bMean.value, 5.0 / 3.0, 1e-12);
  EXPECT_NEAR(r->aUp.value, 1.5 + 4 * kSu, 1e-12);
  EXPECT_NEAR(r->aDown.value, 1.0 + 4 * kSd, 1e-12);
  EXPECT_NEAR(r->a.value, (2.0 + 2 * kSu) - (-1.0 - 2 * kSd), 1e-12);
  EXPECT_DOUBLE_EQ(r->e.atUm, 500);
  EXPECT_DOUBLE_EQ(r->e.toUm, 0);
}

TEST(Iso2302, ExpandedUncertaintyFollowsTheStatedPropagation) {
  const Iso2302Instrument inst{1e-4, 0.1};
  auto r = evaluateIso2302(worked(), inst);
  ASSERT_TRUE(r.ok());
  // E↑: max at 500 µm, min at 1000 µm.
  const double vMu = kSu * kSu / 5 + 0.01;
  EXPECT_NEAR(r->eUp.expandedUm, 2 * std::sqrt(2 * vMu + std::pow(1e-4 * 500, 2)), 1e-12);
  // B at 0 µm (the first of the equal maxima): u²(B_i) = s↑²/n + s↓²/n; no instrument terms.
  EXPECT_NEAR(r->b.expandedUm, 2 * std::sqrt(kSu * kSu / 5 + kSd * kSd / 5), 1e-12);
  // R↓ = 4 s↓: u = 4·s/√(2(n − 1)).
  EXPECT_NEAR(r->rDown.expandedUm, 2 * 4 * kSd / std::sqrt(8.0), 1e-12);
  // A: max x̄↑ + 2s↑ at 500, min x̄↓ − 2s↓ at 0.
  const double vMd = kSd * kSd / 5 + 0.01;
  const double vSu = kSu * kSu / 8, vSd = kSd * kSd / 8;
  EXPECT_NEAR(r->a.expandedUm, 2 * std::sqrt(vMu + 4 * vSu + vMd + 4 * vSd + std::pow(1e-4 * 500, 2)), 1e-12);
  // Without instrument terms U shrinks but stays > 0 (type A).
  auto plain = evaluateIso2302(worked());
  EXPECT_LT(plain->eUp.expandedUm, r->eUp.expandedUm);
  EXPECT_GT(plain->eUp.expandedUm, 0);
}

TEST(Iso2302, ExpandedUncertaintyOfTheReversalCoversMonteCarloSpread) {
  // Same stage, 2000 repetitions of the test: the stated U(B̄) is ≈ 2σ of B̄ over the repetitions.
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, 0.3);
  const std::vector<double> targets{0, 250, 500, 750, 1000};
  double sum = 0, sum2 = 0, uSum = 0;
  const int trials = 2000;
  for (int k = 0; k < trials; ++k) {
    Iso2302Measurements d;
    d.targetsUm = targets;
    for (std::size_t i = 0; i < targets.size(); ++i) {
      d.up.emplace_back();
      d.down.emplace_back();
      for (int j = 0; j < 5; ++j) {
        d.up.back().push_back(0.8 + noise(rng));
        d.down.back().push_back(-0.8 + noise(rng));
      }
    }
    auto r = evaluateIso2302(d);
    ASSERT_TRUE(r.ok());
    sum += r->bMean.value;
    sum2 += r->bMean.value * r->bMean.value;
    uSum += r->bMean.expandedUm;
  }
  const double mean = sum / trials, sd = std::sqrt(sum2 / trials - mean * mean);
  EXPECT_NEAR(mean, 1.6, 0.01);
  EXPECT_NEAR(uSum / trials, 2 * sd, 0.1 * 2 * sd) << "U(B̄) = 2u matches the spread of B̄";
}

TEST(Iso2302, BadInputIsAClearError) {
  Iso2302Measurements d = worked();
  d.up[1] = {1.0};
  auto r = evaluateIso2302(d);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, AnalysisErrc::Iso230Input);
  EXPECT_NE(r.error().message.find("at least 2 in each direction"), std::string::npos) << r.error().message;

  d = worked();
  d.targetsUm[2] = 1000;
  EXPECT_NE(evaluateIso2302(d).error().message.find("twice"), std::string::npos);

  d = worked();
  d.down.pop_back();
  EXPECT_FALSE(evaluateIso2302(d).ok());

  d = worked();
  d.up[0][0] = std::nan("");
  EXPECT_NE(evaluateIso2302(d).error().message.find("non-finite"), std::string::npos);

  EXPECT_FALSE(evaluateIso2302(worked(), {-1e-4, 0}).ok());
  Iso2302Measurements one;
  one.targetsUm = {0};
  one.up = {{1, 2}};
  one.down = {{1, 2}};
  EXPECT_NE(evaluateIso2302(one).error().message.find("at least 2 target"), std::string::npos);
}

TEST(Iso2302, CycleApproachesEveryTargetFromBothSidesAfterAnOverrun) {
  auto c = iso2302Cycle({200, 0, 100}, 2, 50);
  ASSERT_TRUE(c.ok()) << c.error().message;
  ASSERT_EQ(c->size(), 2u * (2 * 3 + 2));
  const std::vector<double> first{-50, 0, 100, 200, 250, 200, 100, 0};
  for (std::size_t k = 0; k < first.size(); ++k) EXPECT_DOUBLE_EQ((*c)[k].positionUm, first[k]) << k;
  EXPECT_EQ((*c)[0].direction, 0);
  EXPECT_EQ((*c)[1].direction, +1);
  EXPECT_EQ((*c)[5].direction, -1);
  EXPECT_EQ((*c)[5].target, 2);
  EXPECT_EQ((*c)[8].repeat, 1);
  // Each measured stop is approached from its own side: ↑ from below, ↓ from above.
  for (std::size_t k = 1; k < c->size(); ++k) {
    const Iso2302Stop& s = (*c)[k];
    if (s.direction != 0) {
      EXPECT_EQ(s.positionUm > (*c)[k - 1].positionUm ? +1 : -1, s.direction) << k;
    }
  }
  EXPECT_FALSE(iso2302Cycle({0, 100}, 1, 50).ok());
  EXPECT_FALSE(iso2302Cycle({0, 0}, 2, 50).ok());
  EXPECT_FALSE(iso2302Cycle({0, 100}, 2, 0).ok());
}
