// applyProfile(): the calibrated motor model (stage.x|y.arx, sysid) and friction threshold
// (controller.friction_threshold_v, friction calibration) reach the loop's Smith predictor.
#include "mtp/runtime/RunConfigProfile.h"

#include <gtest/gtest.h>

#include "SimulatedLoop.h"

#include <cmath>

#include "mtp/command/PathGenerators.h"
#include "mtp/io/ConfigError.h"
#include "mtp/io/ProfileCalibration.h"
#include "mtp/io/ProfileSchema.h"
#include "mtp/runtime/LoopCore.h"

namespace mtp {
namespace {

// What the sysid calibration proposes (SysidCalibration: "stage.<axis>.arx") for a motor with
// β 1.5× the nominal one, at the 1 kHz control period.
nlohmann::json calibratedArx() {
  ArxParams a = arxFromMotor(MotorParams{88.0, 1.5 * 970.6}, 0.001);
  return {{"a1", a.a1}, {"a2", a.a2}, {"b0", a.b0}, {"dt_s", a.dtS}};
}

/// The default profile with calibration records applied the way Accept / `--save` applies them.
Setup calibratedSetup(const nlohmann::json& values, const std::string& kind) {
  nlohmann::json doc = toJson(defaultSetup());
  migrateProfile(doc);
  CalibrationRecord r;
  r.kind = kind;
  r.values = values;
  auto rec = applyCalibration(doc, r);
  EXPECT_TRUE(rec.ok()) << rec.error().message;
  return parseSetup(doc);
}

/// Model output x̂ (X) of every tick of a short line run.
std::vector<double> modelTrace(const RunConfig& cfg) {
  auto core = testing_support::SimulatedLoop::create(defaultSetup(), cfg);
  EXPECT_TRUE(core.ok()) << core.error().message;
  std::vector<double> x;
  if (!core.ok()) return x;
  core->core->onTick([&](const TickSample& s) { x.push_back(s.model.x); });
  for (int i = 0; i < 400 && !core->done(); ++i) core->tick();
  return x;
}

// 600 µm at 600 µm/s: about 1.3 V of drive, so the loop runs the whole 400 ticks traced.
RunConfig lineRun() {
  RunConfig c;
  c.path = linePath(600, 0, 600);
  c.vision = VisionMode::Model;
  return c;
}

double maxDifference(const std::vector<double>& a, const std::vector<double>& b) {
  double m = 0;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) m = std::max(m, std::abs(a[i] - b[i]));
  return m;
}

std::string errorKey(const nlohmann::json& doc) {
  try {
    applyProfile(parseSetup(doc));
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(e.key()), std::string::npos) << "message names the key";
    return e.key();
  }
  return "<no error>";
}

TEST(RunConfigProfile, UncalibratedProfileKeepsTheNominalModel) {
  const RunConfig c = applyProfile(defaultSetup());
  EXPECT_EQ(c.model, PredictorModel{});
  EXPECT_EQ(c.model.variant, PredictorVariant::Linear);
}

TEST(RunConfigProfile, SysidCalibrationBecomesThePredictorModel) {
  const nlohmann::json arx = calibratedArx();
  const mtp::Setup s = calibratedSetup({{"stage.x.arx", arx}, {"stage.y.arx", arx}}, "sysid");
  const RunConfig c = applyProfile(s);
  EXPECT_DOUBLE_EQ(c.model.x.a1, arx["a1"].get<double>());
  EXPECT_DOUBLE_EQ(c.model.x.a2, arx["a2"].get<double>());
  EXPECT_DOUBLE_EQ(c.model.x.b0, arx["b0"].get<double>());
  EXPECT_DOUBLE_EQ(c.model.y.b0, arx["b0"].get<double>());
  EXPECT_EQ(c.model.variant, PredictorVariant::Linear);

  // The loop runs on it: same path, same seed, a model 1.5× as fast predicts different x̂.
  RunConfig nominal = lineRun();
  RunConfig calibrated = applyProfile(s, lineRun());
  const auto a = modelTrace(nominal), b = modelTrace(calibrated);
  ASSERT_EQ(a.size(), 400u);
  ASSERT_EQ(b.size(), 400u);
  EXPECT_GT(maxDifference(a, b), 1.0) << "µm: the calibrated model must change x̂";
  EXPECT_EQ(maxDifference(a, modelTrace(applyProfile(defaultSetup(), lineRun()))), 0.0) << "deterministic";
}

TEST(RunConfigProfile, ArxAtAnotherSamplePeriodIsAccepted) {
  // A model identified at 2 ms still describes the motor (eq. 5.9 conversion in the predictor).
  ArxParams a = arxFromMotor(MotorParams{88.0, 970.6}, 0.002);
  const mtp::Setup s =
      calibratedSetup({{"stage.x.arx", {{"a1", a.a1}, {"a2", a.a2}, {"b0", a.b0}, {"dt_s", 0.002}}}}, "sysid");
  const RunConfig c = applyProfile(s, lineRun());
  EXPECT_DOUBLE_EQ(c.model.x.dtS, 0.002);
  const auto nominal = modelTrace(lineRun()), converted = modelTrace(c);
  ASSERT_EQ(converted.size(), 400u);
  // The same motor: x̂ differs only by the discretisation (ZOH of the continuous model against the
  // backward-Euler ARX of eq. 5.10), far less than a model 1.5× as fast changes it.
  RunConfig faster = lineRun();
  faster.model.x = arxFromMotor(MotorParams{88.0, 1.5 * 970.6}, 0.001);
  const double sameMotor = maxDifference(nominal, converted);
  const double otherMotor = maxDifference(nominal, modelTrace(faster));
  EXPECT_LT(sameMotor, 0.1 * otherMotor) << sameMotor << " vs " << otherMotor << " µm";
}

TEST(RunConfigProfile, FrictionCalibrationSetsTheThresholdOfTheThresholdModel) {
  const mtp::Setup s = calibratedSetup({{"controller.friction_threshold_v", 2.5}}, "friction");
  const RunConfig linear = applyProfile(s, lineRun());
  EXPECT_DOUBLE_EQ(linear.model.frictionThresholdV, 2.5);
  EXPECT_EQ(linear.model.variant, PredictorVariant::Linear) << "a threshold alone does not switch the model";

  // With the friction-threshold model selected the calibrated V_th is the one the loop uses: below
  // 2.5 V the model is held (the table does not move), so at ≈ 1.3 V x̂ differs from the linear
  // model, and from the same model with the nominal 1.25 V threshold.
  nlohmann::json doc = toJson(s);
  doc["controller"]["predictor_model"] = "friction_threshold";
  const RunConfig c = applyProfile(parseSetup(doc), lineRun());
  EXPECT_EQ(c.model.variant, PredictorVariant::FrictionThreshold);
  EXPECT_DOUBLE_EQ(c.model.frictionThresholdV, 2.5);
  RunConfig nominalThreshold = lineRun();
  nominalThreshold.model.variant = PredictorVariant::FrictionThreshold;
  const auto calibrated = modelTrace(c);
  EXPECT_GT(maxDifference(modelTrace(lineRun()), calibrated), 1.0);
  EXPECT_GT(maxDifference(modelTrace(nominalThreshold), calibrated), 1.0);

  // encoder_aided_model still selects eq. 6.14; predictor_model may clear it.
  doc["controller"].erase("predictor_model");
  doc["controller"]["encoder_aided_model"] = true;
  EXPECT_EQ(applyProfile(parseSetup(doc)).model.variant, PredictorVariant::EncoderAided);
  doc["controller"]["predictor_model"] = "linear";
  const RunConfig cleared = applyProfile(parseSetup(doc));
  EXPECT_EQ(cleared.model.variant, PredictorVariant::Linear);
  EXPECT_FALSE(cleared.controller.encoderAidedModel);
}

TEST(RunConfigProfile, BadCalibratedValuesAreNamed) {
  const nlohmann::json base = toJson(defaultSetup());
  auto with = [&](const std::string& pointer, const nlohmann::json& v) {
    nlohmann::json d = base;
    d[nlohmann::json::json_pointer(pointer)] = v;
    return d;
  };
  nlohmann::json arx = calibratedArx();
  EXPECT_EQ(errorKey(with("/stage/x/arx", nlohmann::json::array())), "stage.x.arx");
  EXPECT_EQ(errorKey(with("/stage/x", 3)), "stage.x");
  EXPECT_EQ(errorKey(with("/stage/x/arx/a2", 1.2)), "stage.x.arx.a2");
  EXPECT_EQ(errorKey(with("/stage/y/arx/b0", -1e-4)), "stage.y.arx.b0");
  EXPECT_EQ(errorKey(with("/stage/y/arx/a1", "fast")), "stage.y.arx.a1");
  EXPECT_EQ(errorKey(with("/stage/x/arx/dt_s", 0)), "stage.x.arx.dt_s");
  EXPECT_EQ(errorKey(with("/controller/friction_threshold_v", 20.0)), "controller.friction_threshold_v");
  EXPECT_EQ(errorKey(with("/controller/friction_threshold_v", -1.0)), "controller.friction_threshold_v");
  EXPECT_EQ(errorKey(with("/controller/friction_threshold_v", "1.25")), "controller.friction_threshold_v");
  EXPECT_EQ(errorKey(with("/controller/predictor_model", "smith")), "controller.predictor_model");
  EXPECT_EQ(errorKey(with("/stage/x/arx", arx)), "<no error>");
}

TEST(RunConfigProfile, VisionLossDistanceIsReadAndABadOneNamed) {
  nlohmann::json doc = toJson(defaultSetup());
  EXPECT_DOUBLE_EQ(applyProfile(parseSetup(doc)).safety.visionLossUm, 100.0);
  doc["safety"] = {{"vision_loss_um", 40.0}};
  EXPECT_DOUBLE_EQ(applyProfile(parseSetup(doc)).safety.visionLossUm, 40.0);
  EXPECT_EQ(toJson(parseSetup(doc))["safety"]["vision_loss_um"], 40.0) << "written back";
  doc["safety"]["vision_loss_um"] = 0;  // off
  EXPECT_DOUBLE_EQ(applyProfile(parseSetup(doc)).safety.visionLossUm, 0.0);
  for (const nlohmann::json& bad : {nlohmann::json(-1.0), nlohmann::json("far"), nlohmann::json(2e9)}) {
    doc["safety"]["vision_loss_um"] = bad;
    EXPECT_EQ(errorKey(doc), "safety.vision_loss_um") << bad.dump();
  }
}

TEST(RunConfigProfile, VisionEncoderLimitIsReadAndABadOneNamed) {
  nlohmann::json doc = toJson(defaultSetup());
  EXPECT_DOUBLE_EQ(applyProfile(parseSetup(doc)).safety.visionEncoderUm, SafetyLimits{}.visionEncoderUm);
  doc["safety"] = {{"vision_encoder_um", 120.0}, {"following_error_um", 800.0}};
  const RunConfig c = applyProfile(parseSetup(doc));
  EXPECT_DOUBLE_EQ(c.safety.visionEncoderUm, 120.0);
  EXPECT_DOUBLE_EQ(c.safety.followingErrorUm, 800.0);
  doc["safety"]["vision_encoder_um"] = 0;  // off
  EXPECT_DOUBLE_EQ(applyProfile(parseSetup(doc)).safety.visionEncoderUm, 0.0);
  for (const nlohmann::json& bad : {nlohmann::json(-5.0), nlohmann::json("wide"), nlohmann::json(2e9)}) {
    doc["safety"]["vision_encoder_um"] = bad;
    EXPECT_EQ(errorKey(doc), "safety.vision_encoder_um") << bad.dump();
  }
}

}  // namespace
}  // namespace mtp
