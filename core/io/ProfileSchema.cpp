#include "mtp/io/ProfileSchema.h"

#include "mtp/io/ConfigError.h"

namespace mtp {

int profileSchemaVersion(const nlohmann::json& doc) {
  if (!doc.is_object()) throw ConfigError("", std::string("a profile must be a JSON object, found ") + doc.type_name());
  if (!doc.contains("schema_version") || doc.at("schema_version").is_null()) return 1;
  const auto& v = doc.at("schema_version");
  if (!v.is_number_integer() && !v.is_number_unsigned())
    throw ConfigError("schema_version", std::string("expected a whole number, found ") + v.type_name() +
                                            (v.is_number_float() ? " " + v.dump() : ""));
  const auto n = v.get<long long>();
  if (n < -1000000 || n > 1000000) throw ConfigError("schema_version", "implausible value " + v.dump());
  return static_cast<int>(n);
}

ProfileMigration migrateProfile(nlohmann::json& doc) {
  ProfileMigration m;
  m.fromVersion = profileSchemaVersion(doc);
  if (m.fromVersion > kProfileSchemaVersion)
    throw ConfigError("schema_version", "profile schema " + std::to_string(m.fromVersion) +
                                            " was written by a newer MTP Workbench; this build reads schema " +
                                            std::to_string(kOldestProfileSchemaVersion) + " to " +
                                            std::to_string(kProfileSchemaVersion) +
                                            " — update the program or use a profile saved by this version");
  if (m.fromVersion < kOldestProfileSchemaVersion)
    throw ConfigError("schema_version", "profile schema " + std::to_string(m.fromVersion) +
                                            " is not a known version (oldest readable is " +
                                            std::to_string(kOldestProfileSchemaVersion) + ")");
  int v = m.fromVersion;
  if (v == 1) {
    // 1 → 2: the calibrations section (history of calibration records and the active ids).
    if (doc.contains("calibrations") && !doc.at("calibrations").is_null() && !doc.at("calibrations").is_object())
      throw ConfigError("calibrations", std::string("cannot migrate schema 1: expected an object, found ") +
                                            doc.at("calibrations").type_name());
    if (!doc.contains("calibrations") || doc.at("calibrations").is_null()) {
      doc["calibrations"] = {{"active", nlohmann::json::object()}, {"history", nlohmann::json::array()}};
      m.notes.push_back("schema 1 → 2: added an empty \"calibrations\" section");
    } else {
      m.notes.push_back("schema 1 → 2: kept the existing \"calibrations\" section");
    }
    v = 2;
  }
  doc["schema_version"] = v;
  m.toVersion = v;
  return m;
}

}  // namespace mtp
