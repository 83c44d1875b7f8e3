#pragma once
// Versioning of the profile JSON. A profile carries "schema_version" at its top level; a document
// without it is a version-1 profile (the original DESIGN.md contract: camera, lcd, optics, target
// and free sections). Version 2 adds the "calibrations" section (ProfileCalibration.h).
// Loading migrates older documents in memory, step by step, and refuses documents this build
// cannot read (newer schema, malformed version) with a ConfigError that says why.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace mtp {

/// Schema version this build writes and reads natively.
inline constexpr int kProfileSchemaVersion = 2;
/// Oldest schema version this build can migrate from.
inline constexpr int kOldestProfileSchemaVersion = 1;

/// What migrateProfile() did: the version found, the version now, one note per change.
struct ProfileMigration {
  int fromVersion = kProfileSchemaVersion;
  int toVersion = kProfileSchemaVersion;
  std::vector<std::string> notes;
  bool migrated() const { return fromVersion != toVersion; }
  bool operator==(const ProfileMigration&) const = default;
};

/// Schema version of `doc` (1 when absent). Throws ConfigError("schema_version") when it is not a
/// whole number.
int profileSchemaVersion(const nlohmann::json& doc);

/// Brings `doc` to kProfileSchemaVersion in place. Throws ConfigError naming "schema_version"
/// when the document is newer than this build or older than kOldestProfileSchemaVersion, and
/// ConfigError naming the key when a section it must migrate has the wrong type.
ProfileMigration migrateProfile(nlohmann::json& doc);

}  // namespace mtp
