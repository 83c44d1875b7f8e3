#include "mtp/io/ProfileHardware.h"

#include <gtest/gtest.h>

#include "mtp/io/ConfigError.h"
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

}  // namespace
}  // namespace mtp
