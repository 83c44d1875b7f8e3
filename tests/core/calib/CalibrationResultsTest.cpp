// The results section of calibration reports: u, U = 2u and the checks, on results with known answers.
#include "mtp/calib/CalibErrc.h"
#include "mtp/calib/CalibrationResults.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace mtp;

namespace {

const CalibrationCheck& checkOf(const CalibrationResults& r, const std::string& key) {
  for (const auto& c : r.checks)
    if (c.tolerance.key == key) return c;
  ADD_FAILURE() << "no check " << key;
  return r.checks.front();
}

const CalibrationValue& valueOf(const CalibrationResults& r, const std::string& prefix) {
  for (const auto& v : r.values)
    if (v.name.rfind(prefix, 0) == 0) return v;
  ADD_FAILURE() << "no value " << prefix;
  return r.values.front();
}

nlohmann::json frictionResult() {
  // Two directions of X, 4 ramps each: u = s/√4.
  return {{"threshold_v", {{"x+", 1.2}, {"x-", 1.0}}},
          {"sigma_v", {{"x+", 0.1}, {"x-", 0.2}}},
          {"hysteresis_v", {{"x", 0.2}}},
          {"proposed_threshold_v", 1.1},
          {"proposed_sigma_v", 0.16},
          {"ramps", 8}};
}

nlohmann::json magnificationResult() {
  return {{"inv_magnification", 7.9},
          {"inv_magnification_sigma", 0.0004},
          {"sigma_rel", 0.0004 / 7.9},
          {"lcd_pitch_v_um", 294.0},
          {"lcd_pitch_v_sigma_um", 0.02},
          {"frames", 50},
          {"failed_frames", 0},
          {"cross_check", {{"inv_magnification_x", 7.9 * 1.001}, {"inv_magnification_y", 7.9 * (1 - 0.003)}}}};
}

}  // namespace

TEST(CalibrationResults, FrictionGivesTypeAUncertaintyOfEachDirection) {
  auto r = calibrationResults("friction", frictionResult());
  ASSERT_TRUE(r.ok()) << r.error().message;
  const CalibrationValue& up = valueOf(*r, "breakaway voltage x+");
  EXPECT_DOUBLE_EQ(up.value, 1.2);
  EXPECT_DOUBLE_EQ(up.standardUncertainty, 0.05);
  EXPECT_DOUBLE_EQ(up.expandedUncertainty(), 0.10);
  EXPECT_DOUBLE_EQ(valueOf(*r, "breakaway voltage x-").standardUncertainty, 0.1);
  EXPECT_NEAR(valueOf(*r, "hysteresis x").standardUncertainty, std::hypot(0.05, 0.1), 1e-12);
  EXPECT_TRUE(std::isnan(valueOf(*r, "proposed friction threshold").standardUncertainty))
      << "the mean over directions is not a repeat of one quantity";
  // Largest U is 0.2 V > 0.1 V default: fail; largest spread 0.2 V ≤ 0.2 V: pass.
  EXPECT_EQ(checkOf(*r, "threshold_expanded_v").verdict, CheckVerdict::Fail);
  EXPECT_DOUBLE_EQ(checkOf(*r, "threshold_expanded_v").measured, 0.2);
  EXPECT_EQ(checkOf(*r, "threshold_spread_v").verdict, CheckVerdict::Pass);
  EXPECT_EQ(checkOf(*r, "hysteresis_abs_v").verdict, CheckVerdict::Pass);
  EXPECT_EQ(r->overall(), CheckVerdict::Fail);

  nlohmann::json same = frictionResult();
  same["sigma_v"]["x+"] = 0.0;  // every ramp at the same voltage: no u of 0
  auto z = calibrationResults("friction", same);
  ASSERT_TRUE(z.ok());
  EXPECT_TRUE(std::isnan(valueOf(*z, "breakaway voltage x+").standardUncertainty));
  EXPECT_NE(valueOf(*z, "breakaway voltage x+").uncertaintyBasis.find("below the resolution"), std::string::npos);
}

TEST(CalibrationResults, ProfileTolerancesReplaceTheDefaultsAndAreNamed) {
  const nlohmann::json profile = {{"calibration_tolerances", {{"friction", {{"threshold_expanded_v", 0.25}}}}}};
  auto r = calibrationResults("friction", frictionResult(), profile);
  ASSERT_TRUE(r.ok());
  const CalibrationCheck& c = checkOf(*r, "threshold_expanded_v");
  EXPECT_DOUBLE_EQ(c.tolerance.limit, 0.25);
  EXPECT_EQ(c.tolerance.source, "profile calibration_tolerances.friction.threshold_expanded_v");
  EXPECT_EQ(c.verdict, CheckVerdict::Pass);
  EXPECT_EQ(checkOf(*r, "threshold_spread_v").tolerance.source, "default");
  EXPECT_EQ(r->overall(), CheckVerdict::Pass);

  const nlohmann::json bad = {{"calibration_tolerances", {{"friction", {{"threshold_spread_v", "small"}}}}}};
  auto e = calibrationResults("friction", frictionResult(), bad);
  ASSERT_FALSE(e.ok());
  EXPECT_EQ(e.error().code, CalibErrc::CalibrationTolerance);
  EXPECT_NE(e.error().message.find("calibration_tolerances.friction.threshold_spread_v"), std::string::npos);
}

TEST(CalibrationResults, MagnificationWithoutStandardErrorShowsTheSpreadNotAnUncertainty) {
  auto r = calibrationResults("magnification", magnificationResult());
  ASSERT_TRUE(r.ok());
  const CalibrationValue& m = valueOf(*r, "M⁻¹");
  EXPECT_DOUBLE_EQ(m.value, 7.9);
  EXPECT_TRUE(std::isnan(m.standardUncertainty));
  EXPECT_DOUBLE_EQ(m.spread, 0.0004);
  EXPECT_NE(m.spreadLabel.find("per-frame"), std::string::npos);
  EXPECT_NE(m.uncertaintyBasis.find("inv_magnification_u"), std::string::npos) << "the open field is named";
  EXPECT_EQ(checkOf(*r, "inv_magnification_expanded_rel").verdict, CheckVerdict::NotEvaluated);
  EXPECT_EQ(checkOf(*r, "inv_magnification_spread_rel").verdict, CheckVerdict::Pass);
  // Cross-check: the worse of +0.1 % and −0.3 % against 0.2 %.
  EXPECT_NEAR(checkOf(*r, "cross_check_rel_diff").measured, 0.003, 1e-12);
  EXPECT_EQ(checkOf(*r, "cross_check_rel_diff").verdict, CheckVerdict::Fail);
  EXPECT_EQ(checkOf(*r, "failed_fraction").verdict, CheckVerdict::Pass);

  nlohmann::json withU = magnificationResult();
  withU["inv_magnification_u"] = 0.0002;
  auto s = calibrationResults("magnification", withU);
  ASSERT_TRUE(s.ok());
  EXPECT_DOUBLE_EQ(valueOf(*s, "M⁻¹").expandedUncertainty(), 0.0004);
  EXPECT_NEAR(checkOf(*s, "inv_magnification_expanded_rel").measured, 0.0004 / 7.9, 1e-15);
  EXPECT_EQ(checkOf(*s, "inv_magnification_expanded_rel").verdict, CheckVerdict::Pass) << "5.1e-5 ≤ 1e-4";
}

TEST(CalibrationResults, CoaxialCentreUncertaintyFollowsTheCircleFit) {
  const nlohmann::json result = {{"axis_offset_px", {1.5, -0.5}},
                                 {"axis_offset_um", {3.0, -1.0}},
                                 {"axis_offset_norm_px", std::hypot(1.5, 0.5)},
                                 {"residual_rms_px", 0.05},
                                 {"angles", 8}};
  auto r = calibrationResults("coaxial", result);
  ASSERT_TRUE(r.ok());
  const double u = 0.05 * std::sqrt(8.0 / 5.0) * std::sqrt(2.0 / 8.0);
  EXPECT_NEAR(valueOf(*r, "rotation-axis offset from the principal point, u").standardUncertainty, u, 1e-15);
  EXPECT_NEAR(valueOf(*r, "rotation-axis offset in LCD µm, x").standardUncertainty, 2.0 * u, 1e-15);
  EXPECT_EQ(r->overall(), CheckVerdict::Pass);
}

TEST(CalibrationResults, SysidMarginWithoutCrossoverIsUnboundedAndPasses) {
  const nlohmann::json result = {{"a1", -1.9},
                                 {"a2", 0.9},
                                 {"b0", 1e-4},
                                 {"fit_percent", 75.0},
                                 {"margins", {{"gain_margin_db", nullptr}, {"phase_margin_deg", 45.0}}}};
  auto r = calibrationResults("sysid", result);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(checkOf(*r, "gain_margin_db_min").verdict, CheckVerdict::Pass);
  EXPECT_TRUE(std::isinf(checkOf(*r, "gain_margin_db_min").measured));
  EXPECT_EQ(checkOf(*r, "phase_margin_deg_min").verdict, CheckVerdict::Pass);
  EXPECT_EQ(checkOf(*r, "fit_percent_min").verdict, CheckVerdict::Fail) << "75 % < 80 %";
}

TEST(CalibrationResults, UnknownKindAndBadResultAreClearErrors) {
  auto k = calibrationResults("focus", nlohmann::json::object());
  ASSERT_FALSE(k.ok());
  EXPECT_EQ(k.error().code, CalibErrc::CalibrationKind);
  auto j = calibrationResults("friction", nlohmann::json::array());
  ASSERT_FALSE(j.ok());
  EXPECT_EQ(j.error().code, CalibErrc::CalibrationResult);
}

TEST(CalibrationResults, ConditionsRoundTripAndMergeFieldByField) {
  CalibrationConditions c{"A. Operator", 20.5, "after warm-up"};
  const CalibrationConditions back = calibrationConditionsFromJson(toJson(c));
  EXPECT_EQ(back.operatorName, "A. Operator");
  EXPECT_DOUBLE_EQ(back.temperatureC, 20.5);
  EXPECT_EQ(back.notes, "after warm-up");
  CalibrationConditions over;
  over.notes = "re-measured";
  const CalibrationConditions m = mergeConditions(c, over);
  EXPECT_EQ(m.operatorName, "A. Operator");
  EXPECT_EQ(m.notes, "re-measured");
  EXPECT_TRUE(CalibrationConditions{}.empty());
  EXPECT_TRUE(toJson(CalibrationConditions{})["temperature_c"].is_null());
}
