#include "mtp/control/StateSpace2.h"

#include <gtest/gtest.h>

#include <cmath>

namespace mtp {
namespace {

TEST(MotorModel, DefaultArxConvertsToTheDissertationContinuousPlant) {
  const MotorParams m = motorFromArx(ArxParams{});
  // α = (1/a2 − 1)/Δt, β = b0/(a2Δt²): 38620/(s² + 88s) after × L_CAM (issue 4).
  EXPECT_NEAR(m.alphaPerS, 88.0, 0.01);
  EXPECT_NEAR(m.betaRadPerS2PerV * kLcamUmPerRad, 38620.0, 5.0);
  const ArxParams back = arxFromMotor(m, 0.001);
  EXPECT_NEAR(back.a2, 0.919123, 1e-12);
  EXPECT_NEAR(back.b0, 0.000892098, 1e-15);
  EXPECT_NEAR(back.a1, -1.0 - 0.919123, 1e-12);
}

TEST(MotorModel, DcMotorReducesToEq55) {
  DcMotorParams dc{2.0, 0.0, 0.5, 0.1, 0.3, 0.4};
  const MotorParams m = motorFromDc(dc);
  EXPECT_DOUBLE_EQ(m.alphaPerS, (2.0 * 0.1 + 0.4 * 0.3) / (2.0 * 0.5));
  EXPECT_DOUBLE_EQ(m.betaRadPerS2PerV, 0.3 / (2.0 * 0.5));
}

TEST(StateSpace2, ZohMatchesContinuousStepResponseExactly) {
  const MotorParams m{88.0, 970.6};
  const StateSpace2 ss = zohDiscretize(m, 0.001);
  Eigen::Vector2d x = Eigen::Vector2d::Zero();
  for (int n = 1; n <= 500; ++n) {
    x = ss.a * x + ss.b * 2.0;
    const double t = n * 0.001;
    // θ(t) = Vβ/α·[t − (1 − e^{−αt})/α], ω(t) = Vβ/α·(1 − e^{−αt}) for a step V from rest.
    const double theta =
        2.0 * m.betaRadPerS2PerV / m.alphaPerS * (t - (1.0 - std::exp(-m.alphaPerS * t)) / m.alphaPerS);
    const double omega = 2.0 * m.betaRadPerS2PerV / m.alphaPerS * (1.0 - std::exp(-m.alphaPerS * t));
    ASSERT_NEAR(x(0), theta, 1e-9 * (1 + std::abs(theta))) << "n=" << n;
    ASSERT_NEAR(x(1), omega, 1e-9 * (1 + std::abs(omega))) << "n=" << n;
  }
}

TEST(StateSpace2, ZohOfPureDoubleIntegratorUsesTheLimit) {
  const StateSpace2 ss = zohDiscretize(MotorParams{0.0, 10.0}, 0.01);
  EXPECT_NEAR(ss.b(0), 10.0 * 0.01 * 0.01 / 2.0, 1e-15);
  EXPECT_NEAR(ss.b(1), 10.0 * 0.01, 1e-15);
  EXPECT_DOUBLE_EQ(ss.a(0, 1), 0.01);
}

TEST(StateSpace2, ArxStateSpaceReproducesDifferenceEquation) {
  const ArxParams arx;
  const StateSpace2 ss = arxStateSpace(arx);
  Eigen::Vector2d x = Eigen::Vector2d::Zero();
  double y1 = 0, y2 = 0;
  for (int n = 0; n < 2000; ++n) {
    const double u = 3.0 * std::sin(0.01 * n) + (n % 97 == 0 ? 2.0 : 0.0);
    const double y = -arx.a1 * y1 - arx.a2 * y2 + arx.b0 * u;
    x = ss.a * x + ss.b * u;
    ASSERT_NEAR(x(0), y, 1e-9 * (1 + std::abs(y)));
    ASSERT_NEAR(x(1), (y - y1) / arx.dtS, 1e-6 * (1 + std::abs(y)));
    y2 = y1;
    y1 = y;
  }
}

TEST(StateSpace2, DiscretizeUsesArxOnlyAtItsOwnPeriod) {
  PlantModel pm;
  EXPECT_EQ(discretize(pm, 0.001), arxStateSpace(pm.arx));
  EXPECT_EQ(discretize(pm, 0.0005), zohDiscretize(motorFromArx(pm.arx), 0.0005));
  pm.kind = PlantModelKind::Continuous;
  EXPECT_EQ(discretize(pm, 0.001), zohDiscretize(pm.motor, 0.001));
}

}  // namespace
}  // namespace mtp
