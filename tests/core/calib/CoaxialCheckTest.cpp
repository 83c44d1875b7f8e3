#include "mtp/calib/CoaxialCheck.h"

#include <gtest/gtest.h>

#include <random>

#include "mtp/calib/CalibrationRunner.h"
#include "mtp/calib/SimulatedRig.h"

using namespace mtp;

TEST(CoaxialCheck, CircleFitRecoversCentreOfNoisyArc) {
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0, 0.01);
  std::vector<Eigen::Vector2d> pts;
  for (int i = 0; i < 12; ++i) {
    const double t = 0.3 + i * 0.5;
    pts.push_back({100 + 40 * std::cos(t) + n(rng), -20 + 40 * std::sin(t) + n(rng)});
  }
  auto f = fitCircle(pts);
  ASSERT_TRUE(f.ok());
  EXPECT_NEAR(f->centre.x(), 100, 0.02);
  EXPECT_NEAR(f->centre.y(), -20, 0.02);
  EXPECT_NEAR(f->radius, 40, 0.02);
  EXPECT_FALSE(fitCircle({{0, 0}, {1, 1}, {2, 2}}).ok());
}

TEST(CoaxialCheck, FindsTheRotationAxisOffsetFromThePrincipalPoint) {
  SimulationTruth truth;
  truth.rotationAxisOffsetPx = {4.0, -2.5};
  SimulatedRig sim(defaultSetup(), truth);
  CoaxialOptions o;
  o.angles = 6;
  o.framesPerAngle = 1;
  CoaxialCheck check(sim.rig(), o);
  auto r = runCalibration(check, std::stop_token{});
  ASSERT_TRUE(r.ok()) << r.error().name() << ": " << r.error().message;
  EXPECT_NEAR(r->result["axis_offset_px"][0].get<double>(), 4.0, 0.05);
  EXPECT_NEAR(r->result["axis_offset_px"][1].get<double>(), -2.5, 0.05);
  EXPECT_LT(r->result["residual_rms_px"].get<double>(), 0.05);
  EXPECT_NEAR(sim.plant().axisTheta().position(), 0.0, 1e-3) << "camera back at its start angle";
  for (const auto& l : r->summary) std::cout << l << "\n";
}
