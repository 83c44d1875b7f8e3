#include "mtp/calib/MagnificationCalibration.h"

#include <gtest/gtest.h>

#include "mtp/calib/CalibrationRunner.h"
#include "mtp/calib/SimulatedRig.h"

using namespace mtp;

TEST(MagnificationCalibration, RecoversSimulatedTruthFromReferenceDots) {
  SimulationTruth truth;
  truth.invMagnification = 7.9;  // profile says 7.6641
  truth.seed = 11;
  SimulatedRig sim(defaultSetup(), truth);
  MagnificationOptions opt;
  opt.frames = 20;
  MagnificationCalibration cal(sim.rig(), opt);
  auto r = runCalibration(cal, std::stop_token{});
  ASSERT_TRUE(r.ok()) << r.error().code << ": " << r.error().message;
  const double invM = r->result["inv_magnification"].get<double>();
  EXPECT_NEAR(invM / 7.9 - 1.0, 0.0, 1e-3) << invM;
  EXPECT_NEAR(r->result["lcd_pitch_v_um"].get<double>() / 294.0 - 1.0, 0.0, 2e-3);
  EXPECT_EQ(r->result["frames"].get<int>(), 20);
  EXPECT_GT(r->result["sigma_rel"].get<double>(), 0.0);
  EXPECT_NEAR(r->result["cross_check"]["inv_magnification_x"].get<double>() / 7.9 - 1.0, 0.0, 2e-3);
  EXPECT_DOUBLE_EQ(r->profileValues["optics.inv_magnification"].get<double>(), invM);
  for (const auto& l : r->summary) std::cout << l << "\n";
}
