#include "mtp/control/SmithPredictor.h"

#include <gtest/gtest.h>

#include <cmath>

#include "mtp/control/AxisPlant.h"
#include "mtp/control/ControlErrc.h"

namespace mtp {
namespace {

constexpr std::int64_t kTickNs = 1'000'000;

TEST(SmithPredictor, CorrectionIsTakenAtTheExposureTime) {
  // Plant = model + a constant offset; vision reports the plant 300 ticks late. The correction
  // must equal the offset exactly although the model moved a lot in between (Fig 6.13).
  AxisPlant plant;
  SmithPredictor sp;
  const double offset = 17.5;
  std::vector<double> truth;
  for (int n = 1; n <= 1000; ++n) {
    const double v = 3.0 * std::sin(n * 0.005);
    plant.step(v);
    sp.step(v, n * kTickNs);
    truth.push_back(plant.positionUm() + offset);
    if (n == 700) {
      ASSERT_TRUE(sp.applyMeasurement(truth[399], 400 * kTickNs).ok());
    }
  }
  EXPECT_NEAR(sp.correction(), offset, 1e-9);
  EXPECT_NEAR(sp.feedback(), plant.positionUm() + offset, 1e-9);
}

TEST(SmithPredictor, InterpolatesBetweenTicksAndHoldsCorrection) {
  SmithPredictor sp;
  for (int n = 1; n <= 10; ++n) sp.step(5.0, n * kTickNs);
  const double a = *sp.modelAt(4 * kTickNs), b = *sp.modelAt(5 * kTickNs);
  EXPECT_NEAR(*sp.modelAt(4 * kTickNs + kTickNs / 4), a + 0.25 * (b - a), 1e-12);
  ASSERT_TRUE(sp.applyMeasurement(100.0, 5 * kTickNs).ok());
  const double d = sp.correction();
  EXPECT_NEAR(d, 100.0 - b, 1e-12);
  for (int n = 11; n <= 20; ++n) sp.step(5.0, n * kTickNs);
  EXPECT_EQ(sp.correction(), d);
  EXPECT_NEAR(sp.feedback(), sp.modelOutput() + d, 1e-12);
}

TEST(SmithPredictor, RejectsExposuresOutsideHistory) {
  SmithPredictorParams p;
  p.historyTicks = 16;
  SmithPredictor sp(p);
  EXPECT_FALSE(sp.applyMeasurement(1.0, 0).ok());
  for (int n = 1; n <= 100; ++n) sp.step(1.0, n * kTickNs);
  const Status old = sp.applyMeasurement(1.0, 50 * kTickNs);
  ASSERT_FALSE(old.ok());
  EXPECT_EQ(old.error().code, ControlErrc::ExposureTooOld);
  EXPECT_EQ(sp.applyMeasurement(1.0, 200 * kTickNs).error().code, ControlErrc::ExposureInFuture);
  EXPECT_EQ(sp.applyMeasurement(std::nan(""), 95 * kTickNs).error().code, ControlErrc::BadMeasurement);
  EXPECT_FALSE(sp.hasMeasurement());
  EXPECT_TRUE(sp.applyMeasurement(1.0, 90 * kTickNs).ok());
}

TEST(SmithPredictor, ReinitialiseSetsModelStateLikeEq611) {
  // The continuous form of eq. 5.10 is exactly type 1 (the rounded ARX has a pole at z = 1.0000865).
  SmithPredictorParams p;
  p.model.kind = PlantModelKind::Continuous;
  SmithPredictor sp(p);
  for (int n = 1; n <= 50; ++n) sp.step(4.0, n * kTickNs);
  const double before = *sp.modelAt(50 * kTickNs);
  sp.reinitialise(294.0);
  EXPECT_DOUBLE_EQ(sp.modelOutput(), 294.0);
  sp.step(0.0, 51 * kTickNs);
  // Zero input from rest stays at x_target (velocity 0); old history is kept.
  EXPECT_NEAR(sp.modelOutput(), 294.0, 1e-9);
  EXPECT_DOUBLE_EQ(*sp.modelAt(50 * kTickNs), before);
}

TEST(SmithPredictor, FrictionThresholdAndEncoderVariantsHoldTheModel) {
  SmithPredictorParams p;
  p.variant = PredictorVariant::FrictionThreshold;
  SmithPredictor th(p);
  for (int n = 1; n <= 100; ++n) th.step(1.0, n * kTickNs);
  EXPECT_EQ(th.modelOutput(), 0.0);
  th.step(2.0, 101 * kTickNs);
  EXPECT_GT(th.modelOutput(), 0.0);

  p.variant = PredictorVariant::EncoderAided;
  SmithPredictor en(p);
  for (int n = 1; n <= 100; ++n) en.step(5.0, n * kTickNs, 7);  // encoder never moves
  EXPECT_EQ(en.modelOutput(), 0.0);
  en.step(5.0, 101 * kTickNs, 8);
  EXPECT_GT(en.modelOutput(), 0.0);
}

TEST(AugmentedStability, MatchesEq515ForTheArxModel) {
  const ArxParams arx;
  const double k = 2.0, c = kLcamUmPerRad;
  // Eq. 5.13 form with state [x̂_{i−1}, x̂_i]: Â = [[0, 1], [−a2, −a1]], b̂ = [0, c·b0].
  Eigen::Matrix2d direct;
  direct << 0.0, 1.0, -arx.a2, -arx.a1 - k * c * arx.b0;
  const AugmentedStability s = checkAugmentedStability(arxStateSpace(arx), c, k);
  const std::complex<double> tr = s.eigenvalues[0] + s.eigenvalues[1];
  const std::complex<double> det = s.eigenvalues[0] * s.eigenvalues[1];
  EXPECT_NEAR(tr.real(), direct.trace(), 1e-9);
  EXPECT_NEAR(det.real(), direct(0, 0) * direct(1, 1) - direct(0, 1) * direct(1, 0), 1e-9);
  EXPECT_TRUE(s.stable);
  // The loop becomes unstable when trace < −(1 + det): K > (a2 + 1 − a1... ) ≈ 108.
  const double kCrit = (-arx.a1 + 1.0 + arx.a2) / (c * arx.b0);
  EXPECT_TRUE(checkAugmentedStability(arxStateSpace(arx), c, 0.99 * kCrit).stable);
  EXPECT_FALSE(checkAugmentedStability(arxStateSpace(arx), c, 1.01 * kCrit).stable);
}

}  // namespace
}  // namespace mtp
