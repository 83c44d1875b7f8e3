#include "mtp/io/ProfileFile.h"

#include <gtest/gtest.h>

#include <unistd.h>
#include <filesystem>
#include <fstream>

#include "mtp/io/ConfigError.h"
#include "mtp/io/ProfileCalibration.h"

using namespace mtp;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {
fs::path tempDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("mtp-profile-test-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}
std::string schemaError(json doc) {
  try {
    parseProfile(std::move(doc));
  } catch (const ConfigError& e) {
    return std::string(e.key()) + " | " + e.what();
  }
  return "<loaded>";
}
}  // namespace

TEST(ProfileFile, ShippedDefaultProfileLoadsAsSchemaOneAndMigrates) {
  const LoadedProfile p = loadProfile(fs::path(MTP_SOURCE_DIR) / "resources/profiles/default.json");
  EXPECT_EQ(p.migration.fromVersion, 1);
  EXPECT_EQ(p.migration.toVersion, kProfileSchemaVersion);
  EXPECT_TRUE(p.migration.migrated());
  EXPECT_FALSE(p.migration.notes.empty());
  EXPECT_EQ(toJson(p.setup)["schema_version"], kProfileSchemaVersion);
  EXPECT_TRUE(toJson(p.setup)["calibrations"]["history"].is_array());
  EXPECT_DOUBLE_EQ(p.setup.camera.invMagnification, 7.6641);
}

TEST(ProfileFile, RefusesNewerOrMalformedSchemaWithAClearReason) {
  json doc = toJson(defaultSetup());
  doc["schema_version"] = kProfileSchemaVersion + 1;
  const std::string newer = schemaError(doc);
  EXPECT_NE(newer.find("schema_version"), std::string::npos) << newer;
  EXPECT_NE(newer.find("newer"), std::string::npos) << newer;
  doc["schema_version"] = "two";
  EXPECT_NE(schemaError(doc).find("whole number"), std::string::npos);
  doc["schema_version"] = 0;
  EXPECT_NE(schemaError(doc).find("not a known version"), std::string::npos);
  doc["schema_version"] = 1;
  doc["calibrations"] = 5;
  EXPECT_EQ(schemaError(doc).rfind("calibrations |", 0), 0u) << schemaError(doc);
}

TEST(ProfileFile, SaveIsAtomicAndKeepsUnknownSectionsAndCalibrations) {
  const fs::path dir = tempDir("save");
  const fs::path file = dir / "p.json";
  json doc = toJson(defaultProfile().setup);
  doc["stage"] = {{"vendor_key", {1, 2, 3}}};
  CalibrationRecord r;
  r.kind = "magnification";
  r.values = {{"optics.inv_magnification", 7.9}};
  ASSERT_TRUE(applyCalibration(doc, r).ok());
  saveProfile(file, doc);
  const LoadedProfile back = loadProfile(file);
  EXPECT_FALSE(back.migration.migrated());
  EXPECT_DOUBLE_EQ(back.setup.camera.invMagnification, 7.9);
  EXPECT_EQ(toJson(back.setup)["stage"]["vendor_key"], json({1, 2, 3}));
  EXPECT_EQ(activeCalibrationIds(back.setup.calibrations).size(), 1u);

  // An invalid document is refused and the file on disk stays as it was.
  json bad = doc;
  bad["optics"]["inv_magnification"] = -1;
  EXPECT_THROW(saveProfile(file, bad), ConfigError);
  EXPECT_DOUBLE_EQ(loadProfile(file).setup.camera.invMagnification, 7.9);
  int files = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++files;
  EXPECT_EQ(files, 1) << "no temporary file left behind";
  EXPECT_THROW(saveProfile(dir / "missing-dir" / "p.json", doc), ConfigError);
  fs::remove_all(dir);
}
