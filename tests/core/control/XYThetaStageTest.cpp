#include "mtp/control/XYThetaStage.h"

#include <gtest/gtest.h>

namespace mtp {
namespace {

TEST(XYThetaStage, NoGeometricErrorsByDefault) {
  XYThetaStage stage;
  for (int n = 0; n < 300; ++n) stage.step({3.0, -2.0, 1.0});
  const Pose2 t = stage.truePose(), nom = stage.nominalPose();
  EXPECT_EQ(t, nom);
  EXPECT_GT(nom.x, 0.0);
  EXPECT_LT(nom.y, 0.0);
  EXPECT_NEAR(stage.timeS(), 0.3, 1e-12);
  EXPECT_NEAR(stage.encoderPose().x, nom.x, 2.0 * std::numbers::pi / 1000.0 * kLcamUmPerRad);
}

TEST(XYThetaStage, GeometricErrorsAreSeenOnlyByTheTruePose) {
  XYThetaStageParams p;
  p.errors.cumulativeXPpm = 100.0;
  p.errors.squarenessRad = 1e-3;
  p.errors.pitchAmplitudeYUm = 2.0;
  XYThetaStage stage(p);
  stage.reset({10000.0, 5000.0 + 62.5, 0.0});
  const Pose2 t = stage.truePose();
  const double yAxis = 5062.5 + 2.0 * std::sin(2.0 * std::numbers::pi * 5062.5 / 250.0);
  EXPECT_NEAR(t.x, 10000.0 * (1 + 100e-6) + yAxis * std::sin(1e-3), 1e-9);
  EXPECT_NEAR(t.y, yAxis * std::cos(1e-3), 1e-9);
  EXPECT_NEAR(stage.nominalPose().x, 10000.0, 1e-9);
}

TEST(XYThetaStage, ThermalDriftGrowsWithTime) {
  XYThetaStageParams p;
  p.errors.thermalDriftXUm = 5.0;
  p.errors.thermalTimeConstantS = 1.0;
  XYThetaStage stage(p);
  for (int n = 0; n < 1000; ++n) stage.step({});
  EXPECT_NEAR(stage.truePose().x, 5.0 * (1 - std::exp(-1.0)), 1e-9);
}

}  // namespace
}  // namespace mtp
