#include "mtp/calib/SysidCalibration.h"

#include <gtest/gtest.h>

#include "mtp/calib/CalibrationRunner.h"
#include "mtp/calib/SimulatedRig.h"

using namespace mtp;

TEST(SysidCalibration, IdentifiesTheSimulatedPlantWithinOnePercent) {
  SimulationTruth truth;
  truth.friction = false;
  SimulatedRig sim(defaultSetup(), truth);
  SysidCalibration cal(sim.rig());
  auto r = runCalibration(cal, std::stop_token{});
  ASSERT_TRUE(r.ok()) << r.error().name() << ": " << r.error().message;
  const ArxParams plant = sim.stageParams().x.model.arx;
  EXPECT_NEAR(r->result["a1"].get<double>() / plant.a1, 1.0, 0.01);
  EXPECT_NEAR(r->result["a2"].get<double>() / plant.a2, 1.0, 0.01);
  EXPECT_NEAR(r->result["b0"].get<double>() / plant.b0, 1.0, 0.01);
  EXPECT_GT(r->result["fit_percent"].get<double>(), 95.0);
  EXPECT_LE(r->result["max_excursion_um"].get<double>(), sim.rig().travel().xUm);
  EXPECT_TRUE(r->result["margins"]["gain_margin_db"].is_number());
  for (const auto& l : r->summary) std::cout << l << "\n";
}

TEST(SysidCalibration, ScalesTheChirpDownToFitTheTravel) {
  SimulationTruth truth;
  truth.friction = false;
  SimulatedRig sim(defaultSetup(), truth);
  sim.rig().travel().xUm = 2500;
  SysidCalibration cal(sim.rig());
  const auto checks = cal.preflight();
  bool travelOk = false;
  for (const auto& c : checks)
    if (c.name == "travel free") travelOk = c.ok;
  EXPECT_TRUE(travelOk);
  auto r = runCalibration(cal, std::stop_token{});
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_LT(r->result["amplitude_v"].get<double>(), 5.0);
  for (const auto& l : r->summary) std::cout << l << "\n";
  EXPECT_LE(r->result["max_excursion_um"].get<double>(), 2500.0);
}
