#pragma once
// Reading and writing profile files: schema migration on load (ProfileSchema.h), validation of the
// setup sections and of the calibration records, atomic save (a temporary file in the same folder
// renamed over the target, so an interrupted save never leaves a half-written profile).

#include <filesystem>
#include <nlohmann/json.hpp>

#include "mtp/io/ProfileSchema.h"
#include "mtp/io/Setup.h"

namespace mtp {

/// A profile as loaded: the decoded profile (ProfileCodec) and what the migration did.
struct LoadedProfile {
  Setup setup;
  ProfileMigration migration;
};

/// Migrates and validates a profile document (setup sections and calibrations); throws ConfigError.
LoadedProfile parseProfile(nlohmann::json doc);
/// Reads `file` (ProfileCodec::load); throws ConfigError naming the file and the key ("" for
/// unreadable files, "schema_version" for a profile this build refuses, else the offending key).
LoadedProfile loadProfile(const std::filesystem::path& file);
/// The default profile (defaultSetup()) at the current schema, without calibrations.
LoadedProfile defaultProfile();
/// Validates `doc` (as parseProfile) and writes it atomically to `file` (pretty-printed, schema
/// version set). Throws ConfigError when invalid or when the file cannot be written; the old file
/// is then left untouched.
void saveProfile(const std::filesystem::path& file, const nlohmann::json& doc);

}  // namespace mtp
