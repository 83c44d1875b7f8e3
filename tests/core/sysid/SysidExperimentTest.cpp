#include "mtp/sysid/SysidErrc.h"
#include "mtp/sysid/SysidExperiment.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>

namespace mtp {
namespace {

double relErr(double est, double ref) { return std::abs(est / ref - 1.0); }

TEST(Chirp, HasTheDissertationSegments) {
  const std::vector<double> u = chirpSignal(ChirpParams{}, 0.001);
  ASSERT_EQ(u.size(), 30000u);
  // 20 Hz segment: quarter period = 12.5 ms → peak amplitude.
  EXPECT_NEAR(u[12 - 1 + 1], 5.0 * std::sin(2.0 * std::numbers::pi * 20.0 * 0.013), 1e-12);
  EXPECT_NEAR(u[24000 + 500 - 1], 5.0 * std::sin(2.0 * std::numbers::pi * 0.5 * 0.5), 1e-12);
}

TEST(SysidExperiment, RecoversPlantWithinOnePercentWithoutFriction) {
  for (std::uint64_t seed : {1u, 7u}) {
    SysidExperimentOptions o;
    o.seed = seed;
    const Result<SysidReport> r = runSysidExperiment(AxisPlantParams{}, o);
    ASSERT_TRUE(r.ok());
    EXPECT_LT(relErr(r->estimated.a1, r->plantArx.a1), 0.01);
    EXPECT_LT(relErr(r->estimated.a2, r->plantArx.a2), 0.01);
    EXPECT_LT(relErr(r->estimated.b0, r->plantArx.b0), 0.01);
    EXPECT_GE(r->fitPercent, 95.0);
    EXPECT_EQ(r->samples, 30002);
    // Fig 5.12 with a near-exact model: after 5 s at 5 V (≈ 270 rad) the error is < 0.1 %.
    EXPECT_LT(r->stepError.maxAbsError, 0.27);
  }
}

TEST(SysidExperiment, PlainLeastSquaresIsBiasedByEncoderQuantization) {
  // Why the estimator refines with instrumental variables: the quantization error enters the
  // regressors y_{n−1}, y_{n−2} and, at 5 V, biases b0 by tens of percent.
  SysidExperimentOptions o;
  o.estimator.instrumentalIterations = 0;
  const Result<SysidReport> r = runSysidExperiment(AxisPlantParams{}, o);
  ASSERT_TRUE(r.ok());
  EXPECT_GT(relErr(r->estimated.b0, r->plantArx.b0), 0.1);
}

TEST(SysidExperiment, FrictionBiasesTheLinearModel) {
  AxisPlantParams p;
  p.friction.enabled = true;
  const Result<SysidReport> r = runSysidExperiment(p, {});
  ASSERT_TRUE(r.ok());
  // The axis sticks at every velocity reversal: the linear fit sees more damping (smaller a2) and
  // the free-run validation drifts far off.
  EXPECT_LT(r->estimated.a2, r->plantArx.a2 * 0.99);
  EXPECT_LT(r->fitPercent, 95.0);
  // At 5 V the axis runs far above breakaway; the step error grows with the velocity mismatch.
  EXPECT_GT(r->stepError.maxAbsError, 1.0);
}

TEST(ArxEstimator, RejectsBadInput) {
  std::vector<double> u(100, 0.0), y(100, 0.0);
  EXPECT_EQ(estimateArx21(u, y, 0.001).error().code, SysidErrc::Singular);
  EXPECT_EQ(estimateArx21(u, std::span<const double>(y).first(50), 0.001).error().code, SysidErrc::BadInput);
  y[3] = std::nan("");
  EXPECT_EQ(estimateArx21(u, y, 0.001).error().code, SysidErrc::BadInput);
}

TEST(ArxEstimator, ExactOnNoiseFreeData) {
  const ArxParams truth{-1.8, 0.81, 0.01, 0.001};
  std::vector<double> u(500);
  for (std::size_t n = 0; n < u.size(); ++n) u[n] = std::sin(0.05 * n) + (n % 37 == 0 ? 1.0 : 0.0);
  const std::vector<double> y = simulateArx(truth, u);
  const Result<ArxParams> r = estimateArx21(u, y, 0.001, {0});
  ASSERT_TRUE(r.ok());
  EXPECT_NEAR(r->a1, truth.a1, 1e-9);
  EXPECT_NEAR(r->a2, truth.a2, 1e-9);
  EXPECT_NEAR(r->b0, truth.b0, 1e-9);
  EXPECT_NEAR(fitPercent(y, y), 100.0, 1e-12);
}

TEST(ArxEstimator, StepErrorOfFig512) {
  // 5 V step for 5 s: plant = default ARX, model with b0 1 % low → the error grows linearly with the
  // velocity error (type-1 plant): |e|' → 0.01·β·V/α·(rad/s). The exactly type-1 form of eq. 5.10
  // (a1 = −1 − a2) is used: the rounded coefficients add a slow unstable pole.
  const ArxParams plant = arxFromMotor(motorFromArx(ArxParams{}), 0.001);
  ArxParams model = plant;
  model.b0 *= 0.99;
  const std::vector<double> u(5000, 5.0);
  const StepErrorReport r = stepErrorBound(simulateArx(plant, u), simulateArx(model, u), 0.001);
  const MotorParams m = motorFromArx(plant);
  EXPECT_NEAR(r.finalGrowthPerS, 0.01 * 5.0 * m.betaRadPerS2PerV / m.alphaPerS, 0.01 * 0.55);
  EXPECT_DOUBLE_EQ(r.maxAbsError, r.finalAbsError);
}

// Golden file: the chirp through the default plant (encoder counts every 250th sample) and the
// identified coefficients. Regenerate with MTP_REGEN_GOLDEN=1 after an intended change.
TEST(SysidExperiment, ChirpThroughPlantMatchesGoldenFile) {
  const Result<SysidReport> r = runSysidExperiment(AxisPlantParams{}, {});
  ASSERT_TRUE(r.ok());
  const double count = 2.0 * std::numbers::pi / 1000.0;
  std::ostringstream now;
  now.precision(10);
  now << "# n,u_V,encoder_counts (chirp through the default axis, seed 1)\n";
  for (std::size_t n = 0; n < r->output.size(); n += 250)
    now << n << ',' << r->input[n] << ',' << std::llround(r->output[n] / count) << '\n';
  now << "a1," << r->estimated.a1 << "\na2," << r->estimated.a2 << "\nb0," << r->estimated.b0 << "\nfit,"
      << r->fitPercent << '\n';
  const std::string path = std::string(MTP_SOURCE_DIR) + "/tests/fixtures/sysid/chirp_default_axis.csv";
  if (std::getenv("MTP_REGEN_GOLDEN")) {
    std::ofstream(path) << now.str();
    GTEST_SKIP() << "regenerated " << path;
  }
  std::ifstream in(path);
  ASSERT_TRUE(in) << "missing golden file " << path;
  std::string line;
  std::istringstream cur(now.str());
  std::string curLine;
  int lines = 0;
  while (std::getline(in, line)) {
    ASSERT_TRUE(std::getline(cur, curLine)) << "golden file longer than output";
    ++lines;
    if (line.rfind("a1,", 0) == 0 || line.rfind("a2,", 0) == 0 || line.rfind("b0,", 0) == 0 ||
        line.rfind("fit,", 0) == 0) {
      const double g = std::stod(line.substr(line.find(',') + 1));
      const double c = std::stod(curLine.substr(curLine.find(',') + 1));
      EXPECT_NEAR(c, g, 1e-6 * std::abs(g)) << line;
    } else if (line[0] != '#') {
      // n and counts exact; u to 1e-9 V.
      std::istringstream a(line), b(curLine);
      long n1, n2, c1, c2;
      double u1, u2;
      char k;
      a >> n1 >> k >> u1 >> k >> c1;
      b >> n2 >> k >> u2 >> k >> c2;
      EXPECT_EQ(n1, n2);
      EXPECT_NEAR(u1, u2, 1e-9);
      EXPECT_NEAR(static_cast<double>(c1), static_cast<double>(c2), 1.0) << "sample " << n1;
    }
  }
  EXPECT_FALSE(std::getline(cur, curLine)) << "output longer than golden file";
  EXPECT_GT(lines, 100);
}

}  // namespace
}  // namespace mtp
