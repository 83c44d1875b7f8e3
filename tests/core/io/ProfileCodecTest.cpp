// ProfileCodec: one decoding of every profile key (type, plausible range, cross-key rules) with
// the dotted key in the error; encode() keeps unknown keys and adds none; the text parser names
// the key of a number JSON cannot hold and refuses deep nesting without recursing.
#include "mtp/io/ProfileCodec.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "mtp/io/IoErrc.h"
#include "mtp/io/ProfileFile.h"

namespace mtp {
namespace {

using nlohmann::json;

json fullDoc() {
  return json::parse(R"({
    "schema_version": 2,
    "camera": {"width": 640, "height": 480, "pixel_um": 5.6},
    "lcd": {"pitch_h_um": 294.0, "pitch_v_um": 294.0, "subpixel_order": "RGB", "stripe_fill": 0.8,
            "row_fill": 0.85, "columns": 1280, "rows": 1024},
    "optics": {"inv_magnification": 7.6641, "vendor_lens": "f/8"},
    "target": {"pattern": "crosshair", "polarity": "white_on_black",
               "reference_elements": [[-3, -3], [3, -3], [-4, 4], [4, 4]]},
    "stage": {"x": {"arx": {"a1": -1.91913, "a2": 0.919123, "b0": 0.000892098, "dt_s": 0.001}, "serial": "X-17"},
              "geometric_errors": {"pitch_amplitude_x_um": 0.8, "pitch_amplitude_y_um": 0.6, "pitch_period_um": 250.0,
                                   "pitch_phase_rad": 0.0, "cumulative_x_ppm": 40.0, "cumulative_y_ppm": 30.0,
                                   "squareness_rad": 0.0001, "thermal_drift_x_um": 3.0, "thermal_drift_y_um": 2.0,
                                   "thermal_time_constant_s": 30.0},
              "encoder_counts_per_rev": 2000.0},
    "controller": {"saturation_v": 10.0, "friction_threshold_v": 1.3, "predictor_model": "encoder_aided",
                   "encoder_aided_model": true, "x": {"kp": 0.06, "ti_s": 0.04, "tuned_by": "jo"},
                   "theta": {"kp": 15.0}},
    "safety": {"following_error_um": 800.0, "vision_loss_s": 0.4, "vision_encoder_um": 150.0,
               "travel_x_um": 30000.0, "travel_y_um": 20000.0, "max_speed_um_s": 4000.0,
               "max_accel_um_s2": 1000000.0},
    "hardware": {"camera": 0, "camera_exposure_s": 0.002, "stage": "serial:/dev/ttyACM0"},
    "calibrations": {"active": {}, "history": []},
    "vendor": {"anything": [1, 2, 3]}
  })");
}

std::string errorKey(const json& doc) {
  try {
    (void)ProfileCodec::decodeOrThrow(doc);
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(e.key()), std::string::npos) << "message names the key";
    return e.key();
  }
  return "<no error>";
}

json with(json doc, const std::string& pointer, const json& v) {
  doc[json::json_pointer(pointer)] = v;
  return doc;
}

TEST(ProfileCodec, DecodesEverySectionIntoTypedFields) {
  const mtp::Setup s = ProfileCodec::decodeOrThrow(fullDoc());
  EXPECT_EQ(s.camera.width, 640);
  EXPECT_DOUBLE_EQ(s.camera.invMagnification, 7.6641);
  ASSERT_TRUE(s.stage.arx[0].has_value());
  EXPECT_DOUBLE_EQ(s.stage.arx[0]->b0, 0.000892098);
  EXPECT_FALSE(s.stage.arx[1].has_value());
  ASSERT_TRUE(s.stage.geometricErrors.has_value());
  EXPECT_DOUBLE_EQ(s.stage.geometricErrors->cumulativeXPpm, 40.0);
  EXPECT_DOUBLE_EQ(s.stage.geometricErrors->squarenessRad, 1e-4);
  EXPECT_EQ(s.stage.encoderCountsPerRev, 2000.0);
  EXPECT_EQ(s.controller.saturationV, 10.0);
  EXPECT_EQ(s.controller.frictionThresholdV, 1.3);
  EXPECT_EQ(s.controller.predictorModel, PredictorVariant::EncoderAided);
  EXPECT_EQ(s.controller.encoderAidedModel, true);
  EXPECT_EQ(s.controller.axis[0].kp, 0.06);
  EXPECT_EQ(s.controller.axis[0].tiS, 0.04);
  EXPECT_FALSE(s.controller.axis[0].tdS.has_value());
  EXPECT_EQ(s.controller.axis[1], AxisGainsSection{});
  EXPECT_EQ(s.controller.axis[2].kp, 15.0);
  EXPECT_EQ(s.safety.followingErrorUm, 800.0);
  EXPECT_EQ(s.safety.travelYUm, 20000.0);
  EXPECT_EQ(s.safety.maxAccelUmS2, 1e6);
  EXPECT_EQ(s.hardware.camera, "0");
  EXPECT_EQ(s.hardware.stage, "serial:/dev/ttyACM0");
  EXPECT_TRUE(s.calibrations.history.empty());

  const mtp::Setup d = defaultSetup();
  EXPECT_EQ(d.stage, StageSection{});
  EXPECT_EQ(d.controller, ControllerSection{});
  EXPECT_EQ(d.safety, SafetySection{});
  EXPECT_FALSE(d.hardware.hasCamera());
}

TEST(ProfileCodec, RoundTripKeepsUnknownKeysAndAddsNone) {
  const json doc = fullDoc();
  EXPECT_EQ(ProfileCodec::encode(ProfileCodec::decodeOrThrow(doc)), doc) << "a complete profile comes back unchanged";

  // A sparse profile: nothing is added to the run sections it does not have.
  json sparse = toJson(defaultSetup());
  sparse["controller"] = {{"y", {{"kp", 0.07}}}, {"vendor_mode", 3}};
  const json back = ProfileCodec::encode(ProfileCodec::decodeOrThrow(sparse));
  EXPECT_EQ(back, sparse);
  EXPECT_FALSE(back.contains("safety"));
  EXPECT_FALSE(back.contains("stage"));

  // Changing typed values rewrites their keys only; unknown keys stay, cleared optionals go.
  mtp::Setup s = ProfileCodec::decodeOrThrow(doc);
  s.controller.axis[0].kp = 0.05;
  s.safety.visionLossS.reset();
  s.stage.arx[1] = ArxParams{};
  s.hardware.camera = "rtsp://cam/2";
  const json out = ProfileCodec::encode(s);
  EXPECT_EQ(out["controller"]["x"]["kp"], 0.05);
  EXPECT_EQ(out["controller"]["x"]["tuned_by"], "jo");
  EXPECT_EQ(out["stage"]["x"]["serial"], "X-17");
  EXPECT_EQ(out["optics"]["vendor_lens"], "f/8");
  EXPECT_EQ(out["vendor"]["anything"], json({1, 2, 3}));
  EXPECT_FALSE(out["safety"].contains("vision_loss_s"));
  EXPECT_DOUBLE_EQ(out["stage"]["y"]["arx"]["a2"].get<double>(), ArxParams{}.a2);
  EXPECT_EQ(out["hardware"]["camera"], "rtsp://cam/2");
  EXPECT_EQ(out["hardware"]["stage"], "serial:/dev/ttyACM0");
  const mtp::Setup again = ProfileCodec::decodeOrThrow(out);
  EXPECT_EQ(again.controller, s.controller);
  EXPECT_EQ(again.stage, s.stage);
  EXPECT_EQ(again.safety, s.safety);
  EXPECT_EQ(again.hardware, s.hardware);
}

TEST(ProfileCodec, UnknownKeysSurviveASavedCalibration) {
  const auto file = std::filesystem::temp_directory_path() / ("mtp_codec_" + std::to_string(::getpid()) + ".json");
  json doc = fullDoc();
  CalibrationRecord r;
  r.kind = "friction";
  r.values = {{"controller.friction_threshold_v", 1.6}};
  ASSERT_TRUE(applyCalibration(doc, r).ok());
  saveProfile(file, doc);
  const LoadedProfile p = loadProfile(file);
  EXPECT_EQ(p.setup.controller.frictionThresholdV, 1.6);
  ASSERT_EQ(p.setup.calibrations.history.size(), 1u);
  EXPECT_EQ(p.setup.calibrations.active.at("friction"), p.setup.calibrations.history[0].id);
  const json out = toJson(p.setup);
  EXPECT_EQ(out["vendor"]["anything"], json({1, 2, 3}));
  EXPECT_EQ(out["controller"]["x"]["tuned_by"], "jo");
  EXPECT_EQ(out["hardware"]["camera"], 0) << "a device index stays a number";
  std::filesystem::remove(file);
}

TEST(ProfileCodec, ImplausibleValuesAreRefusedWithTheirKey) {
  const json base = fullDoc();
  const std::pair<json, std::string> cases[] = {
      {with(base, "/camera/pixel_um", 1e308), "camera.pixel_um"},
      {with(base, "/camera/pixel_um", 1e-308), "camera.pixel_um"},
      {with(base, "/camera/width", 20001), "camera.width"},
      {with(base, "/camera/width", 18446744073709551615ull), "camera.width"},
      {with(with(base, "/camera/width", 10000), "/camera/height", 10000), "camera.height"},  // 100 Mpx
      {with(base, "/optics/inv_magnification", 1e308), "optics.inv_magnification"},
      {with(base, "/lcd/columns", 2147483647), "lcd.columns"},
      {with(base, "/lcd/rows", -1), "lcd.rows"},
      {with(base, "/lcd/pitch_h_um", 1e300), "lcd.pitch_h_um"},
      {with(base, "/target/reference_elements/2", json::array({2000000000, 0})), "target.reference_elements[2]"},
      {with(base, "/target/reference_elements/0", json::array({18446744073709551615ull, 0})),
       "target.reference_elements[0]"},
      {with(base, "/target/reference_elements", json::array({json::array({1, 1})})), "target.reference_elements"},
      {with(base, "/controller/x/kp", 1e308), "controller.x.kp"},
      {with(base, "/controller/x/kp", -0.1), "controller.x.kp"},
      {with(base, "/controller/theta/ti_s", "long"), "controller.theta.ti_s"},
      {with(base, "/controller/saturation_v", 0), "controller.saturation_v"},
      {with(base, "/controller/saturation_v", 1e9), "controller.saturation_v"},
      {with(base, "/controller/friction_threshold_v", 11.0), "controller.friction_threshold_v"},  // sat 10 V
      {with(base, "/controller/encoder_aided_model", "yes"), "controller.encoder_aided_model"},
      {with(base, "/safety/following_error_um", -5.0), "safety.following_error_um"},
      {with(base, "/safety/vision_loss_s", -1.0), "safety.vision_loss_s"},
      {with(base, "/safety/travel_x_um", -1.0), "safety.travel_x_um"},
      {with(base, "/safety/travel_y_um", "far"), "safety.travel_y_um"},
      {with(base, "/safety/max_speed_um_s", 0), "safety.max_speed_um_s"},
      {with(base, "/safety/max_accel_um_s2", 1e300), "safety.max_accel_um_s2"},
      {with(base, "/stage/x/arx/a1", -2.0), "stage.x.arx"},  // z² − 2z + 0.919: pole at 1.284
      {with(base, "/stage/x/arx/b0", 0.0), "stage.x.arx.b0"},
      {with(base, "/stage/x/arx/a2", 1.0), "stage.x.arx.a2"},
      {with(base, "/stage/y", json{{"arx", {{"a1", -2.5}, {"a2", 0.9}}}}), "stage.y.arx"},  // pole 2.06
      {with(base, "/stage/geometric_errors/squareness_rad", 2.0), "stage.geometric_errors.squareness_rad"},
      {with(base, "/stage/geometric_errors/pitch_period_um", 0), "stage.geometric_errors.pitch_period_um"},
      {with(base, "/stage/encoder_counts_per_rev", -1000), "stage.encoder_counts_per_rev"},
      {with(base, "/hardware", "usb"), "hardware"},
      {with(base, "/hardware/camera_exposure_s", -1), "hardware.camera_exposure_s"},
      {with(base, "/hardware/stage", "tcp:host:1"), "hardware.stage"},
      {with(base, "/hardware/stage", "udp:host:70000"), "hardware.stage"},
      {with(base, "/hardware/stage", "serial:ttyACM0"), "hardware.stage"},
      {with(base, "/calibrations/active/sysid", "sysid-1"), "calibrations.active.sysid"},
      {with(base, "/schema_version", 99), "schema_version"},
  };
  for (const auto& [doc, key] : cases) EXPECT_EQ(errorKey(doc), key);
  EXPECT_EQ(errorKey(base), "<no error>");
  EXPECT_EQ(errorKey(with(base, "/hardware/stage", "udp:10.0.0.2:5005")), "<no error>");
  EXPECT_EQ(errorKey(with(base, "/controller/x/kp", 0.0)), "<no error>");
}

TEST(ProfileCodec, DecodeReturnsAnErrorNamingTheKey) {
  const auto bad = ProfileCodec::decode(with(fullDoc(), "/controller/x/kp", 1e308));
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().code, IoErrc::BadProfile);
  EXPECT_EQ(bad.error().message.rfind("controller.x.kp: ", 0), 0u) << bad.error().message;
  EXPECT_TRUE(ProfileCodec::decode(fullDoc()).ok());
}

TEST(ProfileCodec, TextParserNamesTheKeyOfAnOverflowingNumber) {
  const auto keyOf = [](const std::string& text) {
    try {
      (void)ProfileCodec::parseText(text, "p.json");
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.file(), "p.json");
      EXPECT_NE(std::string(e.what()).find("'p.json'"), std::string::npos) << e.what();
      return e.key();
    }
    return std::string("<no error>");
  };
  EXPECT_EQ(keyOf(R"({"camera": {"width": 640, "pixel_um": 1e999}})"), "camera.pixel_um");
  EXPECT_EQ(keyOf(R"({"target": {"reference_elements": [[1, 2], [3, -1e999]]}})"), "target.reference_elements[1][1]");
  EXPECT_EQ(keyOf(R"({"camera": {"width": 640,}})"), "camera.width");
  EXPECT_EQ(keyOf(R"({"a": [1, 2, {"b": true}]})"), "<no error>");
  // Nesting: 64 levels are parsed, 65 are refused before anything recurses; a million as well.
  EXPECT_EQ(keyOf(std::string(64, '[') + std::string(64, ']')), "<no error>");
  EXPECT_NE(keyOf(std::string(65, '[') + std::string(65, ']')), "<no error>");
  EXPECT_NE(keyOf("{\"a\":" + std::string(1000000, '[')), "<no error>");
}

TEST(ProfileCodec, LoadNamesTheFileInEveryError) {
  const auto file = std::filesystem::temp_directory_path() / ("mtp_codec_load_" + std::to_string(::getpid()) + ".json");
  std::ofstream(file) << with(fullDoc(), "/safety/vision_encoder_um", -3.0).dump();
  try {
    (void)ProfileCodec::load(file);
    ADD_FAILURE() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "safety.vision_encoder_um");
    EXPECT_EQ(e.file(), file.string());
    EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos);
  }
  EXPECT_THROW((void)ProfileCodec::load(std::filesystem::temp_directory_path()), ConfigError) << "a directory";
  std::filesystem::remove(file);
}

}  // namespace
}  // namespace mtp
