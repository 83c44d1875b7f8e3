#include "mtp/calib/FrictionCalibration.h"

#include <gtest/gtest.h>

#include "mtp/calib/CalibErrc.h"
#include "mtp/calib/CalibrationRunner.h"
#include "mtp/calib/SimulatedRig.h"

using namespace mtp;

TEST(FrictionCalibration, FindsSimulatedBreakawayPerAxisAndDirection) {
  SimulationTruth truth;
  truth.breakawayV = 1.6;
  SimulatedRig sim(defaultSetup(), truth);
  FrictionOptions opt;
  opt.repeats = 3;
  FrictionCalibration cal(sim.rig(), opt);
  auto r = runCalibration(cal, std::stop_token{});
  ASSERT_TRUE(r.ok()) << r.error().name() << ": " << r.error().message;
  for (const char* k : {"x+", "x-", "y+", "y-"}) {
    const double v = r->result["threshold_v"][k].get<double>();
    EXPECT_NEAR(v / 1.6 - 1.0, 0.0, 0.05) << k << " " << v;
    EXPECT_GE(v, 1.6) << "motion cannot start below the breakaway";
  }
  EXPECT_NEAR(r->result["proposed_threshold_v"].get<double>(), 1.6, 0.08);
  EXPECT_EQ(r->result["ramps"].get<int>(), 12);
  EXPECT_LT(std::abs(r->result["hysteresis_v"]["x"].get<double>()), 0.05);
  for (const auto& l : r->summary) std::cout << l << "\n";
}

TEST(FrictionCalibration, CancelMidRampLeavesTheDriveAtZero) {
  SimulatedRig sim(defaultSetup(), SimulationTruth{});
  FrictionCalibration cal(sim.rig(), FrictionOptions{});
  std::stop_source stop;
  RunnerOptions ro;
  ro.progressEvery = 1;
  ro.onProgress = [&](const RunnerProgress& p) {
    if (p.phase.rfind("ramp y+", 0) == 0 && p.phase.find(" at 1.") != std::string::npos) stop.request_stop();
  };
  auto r = runCalibration(cal, stop.get_token(), ro);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, CalibErrc::Cancelled);
  sim.rig().tick();  // the plant applies whatever the drive holds now
  EXPECT_EQ(sim.plant().axisX().appliedVolts(), 0.0);
  EXPECT_EQ(sim.plant().axisY().appliedVolts(), 0.0);
}

TEST(FrictionCalibration, RefusesToMoveWhileTheEStopIsLatched) {
  SimulatedRig sim(defaultSetup(), SimulationTruth{});
  sim.rig().engageEStop();
  FrictionCalibration cal(sim.rig(), FrictionOptions{});
  auto r = runCalibration(cal, std::stop_token{});
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, CalibErrc::PreflightFailed);
  EXPECT_NE(r.error().message.find("e-stop"), std::string::npos);
  EXPECT_EQ(sim.plant().axisX().angleRad(), 0.0);
}
