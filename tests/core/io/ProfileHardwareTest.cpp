#include "mtp/io/ProfileHardware.h"

#include <gtest/gtest.h>

#include "mtp/io/ConfigError.h"
#include "mtp/io/ProfileCodec.h"
#include "mtp/io/ProfileFile.h"

namespace mtp {
namespace {

using nlohmann::json;

TEST(ProfileHardware, AbsentSectionMeansSimulationAndValidValuesAreRead) {
  EXPECT_FALSE(hardwareConfig(json::object()).hasCamera());
  EXPECT_FALSE(hardwareConfig(json{{"hardware", {{"camera", nullptr}}}}).hasCamera());
  EXPECT_EQ(hardwareConfig(json{{"hardware", {{"camera", 0}}}}).camera, "0");
  const HardwareConfig h =
      hardwareConfig(json{{"hardware", {{"camera", "rtsp://cam/1"}, {"camera_exposure_s", 0.002}}}});
  EXPECT_EQ(h.camera, "rtsp://cam/1");
  EXPECT_DOUBLE_EQ(h.cameraExposureS, 0.002);
}

TEST(ProfileHardware, BadValuesNameTheKey) {
  const json bad[] = {json{{"hardware", 3}},
                      json{{"hardware", {{"camera", ""}}}},
                      json{{"hardware", {{"camera", -1}}}},
                      json{{"hardware", {{"camera", 1.5}}}},
                      json{{"hardware", {{"camera", json::array()}}}},
                      json{{"hardware", {{"camera", "0"}, {"camera_exposure_s", -1}}}}};
  const char* keys[] = {"hardware",        "hardware.camera", "hardware.camera",
                        "hardware.camera", "hardware.camera", "hardware.camera_exposure_s"};
  for (size_t i = 0; i < std::size(bad); ++i) {
    try {
      (void)hardwareConfig(bad[i]);
      ADD_FAILURE() << "accepted " << bad[i].dump();
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.key(), keys[i]) << bad[i].dump();
    }
  }
  // Profile loading refuses it too.
  json doc = toJson(defaultProfile().setup);
  doc["hardware"] = {{"camera", true}};
  EXPECT_THROW((void)parseProfile(doc), ConfigError);
  doc["hardware"] = {{"camera", "/dev/video0"}};
  EXPECT_NO_THROW((void)parseProfile(doc));
}

TEST(ProfileHardware, CameraOptionsJoinTheSourceAndGoBackUnderTheirKeysKeepingUnknownOnes) {
  json doc = toJson(defaultProfile().setup);
  doc["hardware"] = {{"camera", "aravis:Fake_1?packet_size=8192"},
                     {"camera_options",
                      {{"pixel_format", "Mono12"},
                       {"roi", {{"x", 8}, {"y", 4}, {"width", 320}, {"height", 240}}},
                       {"exposure_us", 2000},
                       {"gain", 6.5},
                       {"frame_rate_hz", 60},
                       {"trigger", "Line1"},
                       {"vendor_note", "lens A"}}}};
  const mtp::Setup s = ProfileCodec::decodeOrThrow(doc);
  EXPECT_EQ(s.hardware.camera,
            "aravis:Fake_1?pixel_format=Mono12&roi=8,4,320,240&exposure_us=2000&gain=6.5&fps=60&trigger=Line1&packet_"
            "size=8192");
  // Unchanged: the document stays as written.
  EXPECT_EQ(ProfileCodec::encode(s)["hardware"], doc["hardware"]);

  // The Camera dialog's source: its features go to camera_options, the rest stays in the string.
  mtp::Setup changed = s;
  changed.hardware.camera = "aravis:Fake_1?pixel_format=Mono8&exposure_us=1500.25&trigger=software&fake=1";
  const json out = ProfileCodec::encode(changed);
  EXPECT_EQ(out["hardware"]["camera"], "aravis:Fake_1?fake=1");
  EXPECT_EQ(
      out["hardware"]["camera_options"],
      (json{{"pixel_format", "Mono8"}, {"exposure_us", 1500.25}, {"trigger", "software"}, {"vendor_note", "lens A"}}));
  EXPECT_EQ(ProfileCodec::decodeOrThrow(out).hardware.camera, changed.hardware.camera);

  // Another kind of camera: the features go, the unknown key stays (and is no error).
  changed.hardware.camera = "0";
  const json plain = ProfileCodec::encode(changed);
  EXPECT_EQ(plain["hardware"]["camera"], "0");
  EXPECT_EQ(plain["hardware"]["camera_options"], (json{{"vendor_note", "lens A"}}));
  EXPECT_EQ(ProfileCodec::decodeOrThrow(plain).hardware.camera, "0");
  changed.hardware.camera.clear();
  EXPECT_FALSE(ProfileCodec::encode(changed)["hardware"].contains("camera"));

  // A value that does not read as its type stays in the string, for the run's open to refuse.
  changed.hardware.camera = "aravis:10.0.0.7?exposure_us=abc&gain=2";
  const json odd = ProfileCodec::encode(changed);
  EXPECT_EQ(odd["hardware"]["camera"], "aravis:10.0.0.7?exposure_us=abc");
  EXPECT_EQ(odd["hardware"]["camera_options"]["gain"], 2.0);
}

TEST(ProfileHardware, BadCameraOptionsAreRefusedNamingTheDottedKey) {
  auto with = [](const json& options, const std::string& camera = "aravis:Fake_1") {
    return json{{"hardware", {{"camera", camera}, {"camera_options", options}}}};
  };
  const std::pair<json, std::string> bad[] = {
      {with(3), "hardware.camera_options"},
      {with({{"exposure_us", -1}}), "hardware.camera_options.exposure_us"},
      {with({{"exposure_us", 2e7}}), "hardware.camera_options.exposure_us"},
      {with({{"exposure_us", "fast"}}), "hardware.camera_options.exposure_us"},
      {with({{"gain", "high"}}), "hardware.camera_options.gain"},
      {with({{"frame_rate_hz", 0}}), "hardware.camera_options.frame_rate_hz"},
      {with({{"pixel_format", "RGB8"}}), "hardware.camera_options.pixel_format"},
      {with({{"trigger", "Line99"}}), "hardware.camera_options.trigger"},
      {with({{"trigger", 1}}), "hardware.camera_options.trigger"},
      {with({{"roi", {{"x", 0}, {"y", 0}, {"width", 0}, {"height", 10}}}}), "hardware.camera_options.roi.width"},
      {with({{"roi", {{"x", 0}, {"y", 0}, {"width", 10}}}}), "hardware.camera_options.roi.height"},
      {with({{"roi", {{"x", -2}, {"y", 0}, {"width", 10}, {"height", 10}}}}), "hardware.camera_options.roi.x"},
      {with({{"roi", json::array({0, 0, 10, 10})}}), "hardware.camera_options.roi"},
      {with({{"exposure_us", 100}}, "/dev/video0"), "hardware.camera_options"},
  };
  for (const auto& [doc, key] : bad) {
    try {
      (void)hardwareConfig(doc);
      ADD_FAILURE() << "accepted " << doc.dump();
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.key(), key) << doc.dump() << ": " << e.what();
    }
  }
  // Only unknown keys, or null: nothing to refuse, even for another kind of camera.
  EXPECT_EQ(hardwareConfig(with({{"vendor_note", 1}}, "0")).camera, "0");
  EXPECT_EQ(hardwareConfig(with(nullptr)).camera, "aravis:Fake_1");
  EXPECT_EQ(hardwareConfig(with({{"trigger", "free"}})).camera, "aravis:Fake_1");
}

}  // namespace
}  // namespace mtp
