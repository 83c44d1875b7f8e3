#include "mtp/io/Setup.h"

#include <gtest/gtest.h>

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
  const auto tmp = std::filesystem::temp_directory_path() / "mtp_setup_malformed.json";
  std::ofstream(tmp) << "{\"camera\": ";
  EXPECT_THROW(loadSetup(tmp), ConfigError);
  std::filesystem::remove(tmp);
}
