#include "mtp/io/Setup.h"

#include <gtest/gtest.h>

#include <unistd.h>
#include <filesystem>
#include <fstream>

#include "mtp/io/ConfigError.h"

using namespace mtp;
using nlohmann::json;

namespace {
json validDoc() {
  return json::parse(R"({
    "camera": {"width": 640, "height": 480, "pixel_um": 5.6},
    "lcd": {"pitch_h_um": 294.0, "pitch_v_um": 294.0, "subpixel_order": "RGB"},
    "optics": {"inv_magnification": 7.6641},
    "target": {"pattern": "crosshair", "reference_elements": [[-3,-3],[3,-3],[-4,4],[4,4]]},
    "vendor": {"anything": [1, 2, 3]}
  })");
}

std::string errorKey(const json& doc) {
  try {
    parseSetup(doc);
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(e.key()), std::string::npos) << "message names the key";
    return e.key();
  }
  return "<no error>";
}
}  // namespace

TEST(SetupLoader, ParsesTheSharedDatasetSetup) {
  const mtp::Setup s = loadSetup(std::filesystem::path(MTP_SHARED_DIR) / "data/estimation/crosshair/setup.json");
  EXPECT_EQ(s.camera.width, 640);
  EXPECT_EQ(s.camera.height, 480);
  EXPECT_DOUBLE_EQ(s.camera.pixelUm, 5.6);
  EXPECT_DOUBLE_EQ(s.camera.invMagnification, 7.6641);
  EXPECT_DOUBLE_EQ(s.lcd.pitchHUm, 294.0);
  EXPECT_EQ(s.target.pattern, TargetPattern::Crosshair);
  ASSERT_EQ(s.target.referenceElements.size(), 4u);
  EXPECT_EQ(s.target.referenceElements[2], (std::array<int, 2>{-4, 4}));
}

TEST(SetupLoader, KeepsUnknownKeysOnRoundTrip) {
  const mtp::Setup s = parseSetup(validDoc());
  const json out = toJson(s);
  EXPECT_EQ(out["vendor"]["anything"], json::array({1, 2, 3}));
  EXPECT_EQ(parseSetup(out).camera, s.camera);
  EXPECT_EQ(parseSetup(out).lcd, s.lcd);
  EXPECT_EQ(parseSetup(out).target, s.target);
}

TEST(SetupLoader, MissingKeyIsNamed) {
  json d = validDoc();
  d["camera"].erase("pixel_um");
  EXPECT_EQ(errorKey(d), "camera.pixel_um");
  d = validDoc();
  d.erase("optics");
  EXPECT_EQ(errorKey(d), "optics");
}

TEST(SetupLoader, WrongTypeIsNamed) {
  json d = validDoc();
  d["camera"]["width"] = "640";
  EXPECT_EQ(errorKey(d), "camera.width");
  d = validDoc();
  d["lcd"] = 3;
  EXPECT_EQ(errorKey(d), "lcd");
  d = validDoc();
  d["target"]["reference_elements"][1] = json::array({1.5, 2});
  EXPECT_EQ(errorKey(d), "target.reference_elements[1]");
}

TEST(SetupLoader, ImpossibleValuesAreNamed) {
  json d = validDoc();
  d["lcd"]["pitch_h_um"] = 0;
  EXPECT_EQ(errorKey(d), "lcd.pitch_h_um");
  d = validDoc();
  d["lcd"]["pitch_v_um"] = -294;
  EXPECT_EQ(errorKey(d), "lcd.pitch_v_um");
  d = validDoc();
  d["camera"]["pixel_um"] = -1.0;
  EXPECT_EQ(errorKey(d), "camera.pixel_um");
  d = validDoc();
  d["camera"]["height"] = 0;
  EXPECT_EQ(errorKey(d), "camera.height");
  d = validDoc();
  d["optics"]["inv_magnification"] = 0.0;
  EXPECT_EQ(errorKey(d), "optics.inv_magnification");
  d = validDoc();
  d["lcd"]["subpixel_order"] = "GRB";
  EXPECT_EQ(errorKey(d), "lcd.subpixel_order");
  d = validDoc();
  d["target"]["pattern"] = "spiral";
  EXPECT_EQ(errorKey(d), "target.pattern");
}

TEST(SetupLoader, UnreadableAndMalformedFilesAreRefused) {
  EXPECT_THROW(loadSetup("/nonexistent/setup.json"), ConfigError);
  const auto tmp = std::filesystem::temp_directory_path() /
                   ("mtp_setup_malformed_" + std::to_string(::getpid()) + ".json");  // ctest runs in parallel
  std::ofstream(tmp) << "{\"camera\": ";
  EXPECT_THROW(loadSetup(tmp), ConfigError);
  std::filesystem::remove(tmp);
}

TEST(SetupLoader, ReadsTheOffsetCodeLayout) {
  EXPECT_EQ(parseSetup(validDoc()).target.offsetCode, OffsetCodeLayout{}) << "absent: the defaults";
  json d = validDoc();
  d["target"]["offset_code"] = {{"enabled", true},  {"x_start_dx", 4}, {"x_start_dy", -8},
                                {"y_start_dx", -9}, {"y_start_dy", 3}, {"x_word_bits", 6},
                                {"y_word_bits", 8}, {"step_um", 1.5},  {"intensity", 200}};
  const mtp::Setup s = parseSetup(d);
  const OffsetCodeLayout& c = s.target.offsetCode;
  EXPECT_TRUE(c.enabled);
  EXPECT_EQ(c.xStartDx, 4);
  EXPECT_EQ(c.xStartDy, -8);
  EXPECT_EQ(c.yStartDx, -9);
  EXPECT_EQ(c.yStartDy, 3);
  EXPECT_EQ(c.xWordBits, 6);
  EXPECT_EQ(c.yWordBits, 8);
  EXPECT_DOUBLE_EQ(c.stepUm, 1.5);
  EXPECT_EQ(c.intensity, 200);
  // The layout drives what is drawn: the X start marker sits in column x_start_dx.
  auto word = encodeOffset(30.0, 60.0, s.lcd, c);
  ASSERT_TRUE(word.ok()) << word.error().message;
  EXPECT_EQ(word->xCode, 20);  // 30 µm / 1.5 µm
  for (const OffsetCodeCell& cell : offsetCodeCells(*word, c)) {
    if (cell.axis == OffsetCodeAxis::X && cell.role == OffsetCodeRole::Start) {
      EXPECT_EQ(cell.dx, 4);
    }
  }
  // Round trip through toJson, and a partial object keeps the other defaults.
  EXPECT_EQ(parseSetup(toJson(s)).target.offsetCode, c);
  d = validDoc();
  d["target"]["offset_code"] = {{"x_start_dx", 6}};
  OffsetCodeLayout expected;
  expected.xStartDx = 6;
  EXPECT_EQ(parseSetup(d).target.offsetCode, expected);
  EXPECT_EQ(parseSetup(toJson(parseSetup(d))).target.offsetCode, expected);
}

TEST(SetupLoader, BadOffsetCodeValuesAreNamed) {
  const std::pair<json, std::string> cases[] = {
      {json("on"), "target.offset_code"},
      {json{{"enabled", "yes"}}, "target.offset_code.enabled"},
      {json{{"x_start_dx", 2.5}}, "target.offset_code.x_start_dx"},
      {json{{"y_start_dy", 1000}}, "target.offset_code.y_start_dy"},
      {json{{"x_word_bits", 0}}, "target.offset_code.x_word_bits"},
      {json{{"y_word_bits", 40}}, "target.offset_code.y_word_bits"},
      {json{{"step_um", -3}}, "target.offset_code.step_um"},
      {json{{"step_um", 98.0}}, "target.offset_code.step_um"},  // not below the stripe pitch 294/3
      {json{{"intensity", 300}}, "target.offset_code.intensity"},
      {json{{"stepum", 3}}, "target.offset_code.stepum"},  // a misspelt key is not silently ignored
  };
  for (const auto& [value, key] : cases) {
    json d = validDoc();
    d["target"]["offset_code"] = value;
    EXPECT_EQ(errorKey(d), key) << value.dump();
  }
}
