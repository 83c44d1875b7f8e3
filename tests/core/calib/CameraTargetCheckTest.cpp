#include "mtp/calib/CameraTargetCheck.h"

#include <gtest/gtest.h>

#include "mtp/calib/CalibrationRunner.h"
#include "mtp/calib/SimulatedRig.h"

using namespace mtp;

TEST(CameraTargetCheck, ContrastFollowsEquation48) {
  EXPECT_DOUBLE_EQ(CameraTargetCheck::contrastPercent(200, 20), 180.0 / 220.0 * 100.0);
  EXPECT_DOUBLE_EQ(CameraTargetCheck::contrastPercent(0, 0), 0.0);
}

TEST(CameraTargetCheck, WhiteTargetHasTheHigherContrastAndLayoutIsRestored) {
  SimulatedRig sim(defaultSetup(), SimulationTruth{});
  CameraTargetCheck check(sim.rig());
  auto r = runCalibration(check, std::stop_token{});
  ASSERT_TRUE(r.ok()) << r.error().message;
  const double white = r->result["white_on_black"]["contrast_percent"].get<double>();
  const double black = r->result["black_on_white"]["contrast_percent"].get<double>();
  EXPECT_GT(white, black);
  EXPECT_GT(white, 50.0);
  EXPECT_EQ(r->result["recommended_polarity"], "white_on_black");
  EXPECT_TRUE(r->result["focus_line_sigma_px"].is_number());
  EXPECT_EQ(sim.rig().layout().polarity, TargetPolarity::WhiteOnBlack);
  for (const auto& l : r->summary) std::cout << l << "\n";
}

TEST(CameraTargetCheck, SaturatedCameraIsReported) {
  SimulationTruth truth;
  truth.render.gainDn = 4000;  // far too much light
  SimulatedRig sim(defaultSetup(), truth);
  CameraTargetCheck check(sim.rig());
  auto r = runCalibration(check, std::stop_token{});
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_NE(r->result["white_on_black"]["exposure"].get<std::string>().find("saturated"), std::string::npos);
}
