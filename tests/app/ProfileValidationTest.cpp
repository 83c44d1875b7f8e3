// One validation of the profile (io/ProfileCodec) behind every command: a bad profile is refused
// by check-setup, simulate, calibrate and stats alike, exit 2, naming the file and the same dotted key;
// numeric options with no plausible meaning (--seed -1, sysid --amplitude 1e-300) are refused.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "CliRun.h"
#include "mtp/io/Setup.h"

namespace {

using cli_test::Output;
using nlohmann::json;

struct BadProfile {
  std::string pointer;  ///< JSON pointer of the change ("" = replace with `text`)
  json value;
  std::string key;   ///< dotted key every command must name
  std::string text;  ///< raw file text instead of a changed default profile
};

std::filesystem::path writeProfile(const BadProfile& b, int i) {
  const auto dir = std::filesystem::temp_directory_path() / ("mtp-profile-validation-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto file = dir / ("bad" + std::to_string(i) + ".json");
  std::ofstream out(file);
  if (!b.text.empty()) {
    out << b.text;
  } else {
    json doc = mtp::toJson(mtp::defaultSetup());
    doc[json::json_pointer(b.pointer)] = b.value;
    out << doc.dump(2);
  }
  return file;
}

TEST(ProfileValidation, EveryCommandRefusesABadProfileWithTheSameKey) {
  const std::string defaultText = mtp::toJson(mtp::defaultSetup()).dump();
  std::string overflow = defaultText;
  overflow.replace(overflow.find("\"pixel_um\":5.6"), 14, "\"pixel_um\":1e999");
  const BadProfile cases[] = {
      {"/camera/pixel_um", 1e308, "camera.pixel_um", ""},
      {"/camera/pixel_um", 1e-308, "camera.pixel_um", ""},
      {"/optics/inv_magnification", 1e308, "optics.inv_magnification", ""},
      {"/lcd/columns", 2147483647, "lcd.columns", ""},
      {"/target/reference_elements/1", json::array({2000000000, 0}), "target.reference_elements[1]", ""},
      {"/target/reference_elements/1", json::array({18446744073709551615ull, 0}), "target.reference_elements[1]", ""},
      {"/controller/x/kp", 1e308, "controller.x.kp", ""},
      {"/controller/saturation_v", 0, "controller.saturation_v", ""},
      {"/safety/following_error_um", -1.0, "safety.following_error_um", ""},
      {"/safety/travel_x_um", "wide", "safety.travel_x_um", ""},
      {"/stage/x/arx", json{{"a1", -2.2}, {"a2", 0.9}, {"b0", 0.001}, {"dt_s", 0.001}}, "stage.x.arx", ""},
      {"/hardware", json{{"camera", 1.5}}, "hardware.camera", ""},
      {"", nullptr, "camera.pixel_um", overflow},
  };
  int i = 0;
  for (const BadProfile& b : cases) {
    const std::string file = writeProfile(b, i++).string();
    const std::string label = b.key + " (" + (b.text.empty() ? b.value.dump() : "1e999") + ")";
    for (const std::string& cmd : {"check-setup '" + file + "'", "simulate --path line --profile '" + file + "'",
                                   "calibrate magnification --simulate --frames 5 --profile '" + file + "'",
                                   "stats --setup '" + file + "' /nonexistent/frame.png"}) {
      const Output o = cli_test::runMtpSplit(cmd);
      EXPECT_EQ(o.status, 2) << cmd << ": " << label << "\n" << o.out << o.err;
      EXPECT_NE(o.err.find(b.key + ":"), std::string::npos) << cmd << ": " << label << "\n" << o.err;
      EXPECT_NE(o.err.find(file), std::string::npos) << cmd << " names the file\n" << o.err;
    }
  }
  std::filesystem::remove_all(std::filesystem::temp_directory_path() /
                              ("mtp-profile-validation-" + std::to_string(::getpid())));
}

TEST(ProfileValidation, ABadHardwareSectionIsRefusedByCheckSetupToo) {
  const std::string file = writeProfile({"/hardware/stage", "usb0", "hardware.stage", ""}, 100).string();
  const Output c = cli_test::runMtpSplit("check-setup '" + file + "'");
  EXPECT_EQ(c.status, 2);
  EXPECT_NE(c.err.find("hardware.stage"), std::string::npos) << c.err;
  const Output good = cli_test::runMtpSplit(
      "check-setup '" + writeProfile({"/hardware/stage", "udp:127.0.0.1:5005", "", ""}, 101).string() + "'");
  EXPECT_EQ(good.status, 0) << good.err;
  EXPECT_EQ(good.last["hardware"]["stage"], "udp:127.0.0.1:5005");
  std::filesystem::remove_all(std::filesystem::temp_directory_path() /
                              ("mtp-profile-validation-" + std::to_string(::getpid())));
}

TEST(ProfileValidation, NegativeSeedsAndAVanishingAmplitudeAreRefused) {
  for (const std::string& cmd :
       {std::string("simulate --path line --seed -1"), std::string("calibrate magnification --simulate --seed -1"),
        std::string("sysid --simulate --seed -1")}) {
    const Output o = cli_test::runMtpSplit(cmd);
    EXPECT_EQ(o.status, 2) << cmd << "\n" << o.out << o.err;
    EXPECT_NE(o.err.find("--seed"), std::string::npos) << cmd << "\n" << o.err;
  }
  const Output a = cli_test::runMtpSplit("sysid --simulate --amplitude 1e-300");
  EXPECT_EQ(a.status, 2) << a.out << a.err;
  EXPECT_NE(a.err.find("--amplitude must be in"), std::string::npos) << a.err;
}

}  // namespace
