#include "mtp/control/AxisPlant.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace mtp {
namespace {

TEST(AxisPlant, DefaultIsDissertationArxAxis) {
  AxisPlant plant;
  // One step of 5 V from rest: θ_1 = b0·V (eq. 5.10), output = L_CAM·θ.
  plant.step(5.0);
  EXPECT_NEAR(plant.angleRad(), 0.000892098 * 5.0, 1e-15);
  EXPECT_NEAR(plant.positionUm(), kLcamUmPerRad * 0.000892098 * 5.0, 1e-12);
}

TEST(AxisPlant, SaturatesDriveVoltage) {
  AxisPlant a, b;
  a.step(100.0);
  b.step(kDriveSaturationV);
  EXPECT_TRUE(a.saturated());
  EXPECT_FALSE(b.saturated());
  EXPECT_DOUBLE_EQ(a.appliedVolts(), kDriveSaturationV);
  EXPECT_DOUBLE_EQ(a.angleRad(), b.angleRad());
  a.step(std::nan(""));
  EXPECT_EQ(a.appliedVolts(), 0.0);
}

TEST(AxisPlant, EncoderQuantizesToCountsPerRev) {
  AxisPlant plant;
  plant.reset(2.0 * std::numbers::pi * 0.0105);  // 10.5 counts
  EXPECT_EQ(plant.encoderCounts(), 10);
  EXPECT_NEAR(plant.encoderAngleRad(), 2.0 * std::numbers::pi * 0.010, 1e-12);
  plant.reset(-2.0 * std::numbers::pi * 0.0005);
  EXPECT_EQ(plant.encoderCounts(), -1);
}

TEST(AxisPlant, StaticFrictionHoldsBelowBreakaway) {
  AxisPlantParams p;
  p.friction.enabled = true;
  AxisPlant plant(p);
  for (int n = 0; n < 1000; ++n) plant.step(1.2);
  EXPECT_EQ(plant.angleRad(), 0.0);
  EXPECT_TRUE(plant.stuck());
  for (int n = 0; n < 1000; ++n) plant.step(1.3);
  EXPECT_GT(plant.angleRad(), 0.0);
  EXPECT_FALSE(plant.stuck());
}

TEST(AxisPlant, CoulombFrictionReducesSteadyVelocityAndAxisSticksWhenDriveStops) {
  AxisPlantParams lin;
  lin.model.kind = PlantModelKind::Continuous;
  AxisPlantParams fr = lin;
  fr.friction.enabled = true;
  AxisPlant a(lin), b(fr);
  for (int n = 0; n < 2000; ++n) {
    a.step(5.0);
    b.step(5.0);
  }
  // Steady velocity β·V_eff/α with V_eff = V − V_C.
  EXPECT_NEAR(a.velocityRadS(), 970.6 * 5.0 / 88.0, 1e-3);
  EXPECT_NEAR(b.velocityRadS(), 970.6 * 4.0 / 88.0, 1e-3);
  for (int n = 0; n < 200; ++n) b.step(0.0);
  EXPECT_TRUE(b.stuck());
  EXPECT_EQ(b.velocityRadS(), 0.0);
}

TEST(AxisPlant, FrictionOffIsLinear) {
  AxisPlant a, b;
  for (int n = 0; n < 500; ++n) {
    a.step(2.0 * std::sin(n * 0.01));
    b.step(4.0 * std::sin(n * 0.01));
  }
  EXPECT_NEAR(b.angleRad(), 2.0 * a.angleRad(), 1e-9 * std::abs(b.angleRad()));
}

}  // namespace
}  // namespace mtp
