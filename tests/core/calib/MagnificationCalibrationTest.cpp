#include "mtp/calib/MagnificationCalibration.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>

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
  ASSERT_TRUE(r.ok()) << r.error().name() << ": " << r.error().message;
  const double invM = r->result["inv_magnification"].get<double>();
  EXPECT_NEAR(invM / 7.9 - 1.0, 0.0, 1e-3) << invM;
  EXPECT_NEAR(r->result["lcd_pitch_v_um"].get<double>() / 294.0 - 1.0, 0.0, 2e-3);
  EXPECT_EQ(r->result["frames"].get<int>(), 20);
  EXPECT_GT(r->result["sigma_rel"].get<double>(), 0.0);
  EXPECT_EQ(r->result["method"], "stepped_lines");
  EXPECT_NEAR(r->result["dots"]["inv_magnification"].get<double>() / 7.9 - 1.0, 0.0, 2e-3);
  EXPECT_DOUBLE_EQ(r->profileValues["optics.inv_magnification"].get<double>(), invM);
  for (const auto& l : r->summary) std::cout << l << "\n";
}

// The wizard's conditions (truth = the profile's M⁻¹ 7.6641 and V 294 µm, the panel's mura, θ 0.004):
// the result lies within its expanded uncertainty (k = 2) of the truth for several noise seeds and
// target offsets, and that uncertainty is a standard error of the result, far below the dots'
// per-frame spread. The dots alone carry the panel's fixed pattern (their stripes' brightness
// moves their centroids along LCD X): reported, but not the result.
TEST(MagnificationCalibration, SteppedLinesAreUnbiasedWithinTheirStandardError) {
  const Eigen::Vector2d offsets[] = {{0, 0}, {0.37, -0.21}, {40.3, 20.6}};
  for (int k = 0; k < 3; ++k) {
    SimulationTruth truth;
    truth.seed = 101 + k;
    truth.targetOffsetPx = offsets[k];
    SimulatedRig sim(defaultSetup(), truth);
    MagnificationOptions opt;
    opt.frames = 20;
    MagnificationCalibration cal(sim.rig(), opt);
    auto r = runCalibration(cal, std::stop_token{});
    ASSERT_TRUE(r.ok()) << r.error().name() << ": " << r.error().message;
    const double invM = r->result["inv_magnification"], uM = r->result["inv_magnification_u_k2"];
    const double v = r->result["lcd_pitch_v_um"], uV = r->result["lcd_pitch_v_u_k2_um"];
    std::cout << "seed " << truth.seed << ": M⁻¹ " << invM << " ± " << uM << " (truth " << sim.trueInvMagnification()
              << "), V " << v << " ± " << uV << "; dots " << r->result["dots"]["inv_magnification"] << " ± "
              << r->result["dots"]["inv_magnification_u_k2"] << "\n";
    EXPECT_EQ(r->result["method"], "stepped_lines");
    EXPECT_EQ(r->result["coverage_factor"], 2);
    EXPECT_LE(std::abs(invM - sim.trueInvMagnification()), uM) << k;
    EXPECT_LE(std::abs(v - sim.truePitchVUm()), uV) << k;
    // A standard error of the result (≈ 1.7·10⁻⁴ at k = 2), below the dots' per-frame spread (≈ 2.7·10⁻⁴).
    EXPECT_GT(uM, 0.0);
    EXPECT_LT(uM / invM, 2e-4);
    EXPECT_LT(uM, r->result["dots"]["inv_magnification_sigma_per_frame"].get<double>());
    EXPECT_DOUBLE_EQ(r->profileValues["optics.inv_magnification"].get<double>(), invM);
    EXPECT_DOUBLE_EQ(r->profileValues["lcd.pitch_v_um"].get<double>(), v);
  }
}

// Without the cross-check the result is the dots' mean with the standard error of that mean.
TEST(MagnificationCalibration, DotsAloneReportTheStandardErrorOfTheirMean) {
  SimulationTruth truth;
  truth.seed = 7;
  SimulatedRig sim(defaultSetup(), truth);
  MagnificationOptions opt;
  opt.frames = 16;
  opt.crossCheck = false;
  MagnificationCalibration cal(sim.rig(), opt);
  auto r = runCalibration(cal, std::stop_token{});
  ASSERT_TRUE(r.ok()) << r.error().name() << ": " << r.error().message;
  EXPECT_EQ(r->result["method"], "dots");
  const double spread = r->result["dots"]["inv_magnification_sigma_per_frame"];
  EXPECT_NEAR(r->result["inv_magnification_u_k2"].get<double>(), 2 * spread / 4.0, 1e-12);  // 2σ/√16
  EXPECT_DOUBLE_EQ(r->result["inv_magnification"].get<double>(), r->result["dots"]["inv_magnification"].get<double>());
}
