#pragma once
// Calibration records in the profile (schema 2, ProfileSchema.h):
//   "calibrations": {
//     "active":  {"magnification": "magnification-20261213T010203Z-3f2a", ...},   // kind → id
//     "history": [ {record}, ... ]                                               // oldest first
//   }
// A record names the profile keys it set ("values", dotted keys such as "optics.inv_magnification"),
// the values those keys had before ("previous", null = key was absent), the figures that justify it
// (mean, σ, frames, fit %, ...), its date and id. Applying a record writes its values into the
// document and makes it the active one of its kind; restoring undoes the active record of a kind
// (writes its "previous" values back) and re-activates the record it replaced. History is never
// rewritten except for each record's "status".

#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "mtp/base/Result.h"

namespace mtp {

/// One calibration as stored in a profile's history.
struct CalibrationRecord {
  std::string id;       ///< Unique id, e.g. "magnification-20261213T010203Z-3f2a".
  std::string kind;     ///< "magnification", "friction", "sysid", "camera_target", "coaxial", …
  std::string dateUtc;  ///< ISO 8601 UTC, e.g. "2026-12-13T01:02:03Z".
  nlohmann::json values = nlohmann::json::object();    ///< dotted profile key → value set.
  nlohmann::json previous = nlohmann::json::object();  ///< dotted key → value before (null: absent).
  nlohmann::json figures = nlohmann::json::object();   ///< justifying figures (free JSON).
  std::string replaces;  ///< Id of the record of this kind that was active before ("" none).
  std::string source;    ///< Who made it: "mtp calibrate", "wizard", …
  bool simulated = false;
  std::string status = "active";  ///< "active", "superseded" or "withdrawn" (undone by a restore).
  bool operator==(const CalibrationRecord&) const = default;
};

/// The "calibrations" section as read: every record (oldest first) and kind → id of the active one.
struct ProfileCalibrations {
  std::vector<CalibrationRecord> history;
  std::map<std::string, std::string> active;
  bool operator==(const ProfileCalibrations&) const = default;
};

/// Reads the section of `doc` (empty when absent) and checks that every active id names a record of
/// its kind in the history. Throws ConfigError naming the key.
ProfileCalibrations profileCalibrations(const nlohmann::json& doc);
/// Ids of the active calibrations, ordered by kind.
std::vector<std::string> activeCalibrationIds(const ProfileCalibrations& calibrations);
/// One line for a status bar: "magnification-… · friction-…" or "uncalibrated".
std::string calibrationStatusText(const ProfileCalibrations& calibrations);

/// The record as its JSON object in "calibrations.history".
nlohmann::json toJson(const CalibrationRecord& record);
/// Parses one history entry; throws ConfigError naming `path` + the key.
CalibrationRecord calibrationRecordFromJson(const nlohmann::json& j, const std::string& path);

/// All records of the profile, oldest first (empty without a calibrations section). Throws
/// ConfigError naming the key when the section is malformed.
std::vector<CalibrationRecord> calibrationHistory(const nlohmann::json& doc);
/// kind → id of the active calibration of that kind. Throws ConfigError when malformed.
std::map<std::string, std::string> activeCalibrations(const nlohmann::json& doc);
/// Ids of the active calibrations, ordered by kind (what RunProvenance::calibration_ids and the
/// status bar show).
std::vector<std::string> activeCalibrationIds(const nlohmann::json& doc);
/// The active record of `kind`, if any.
Result<CalibrationRecord> activeCalibration(const nlohmann::json& doc, const std::string& kind);
/// One line for a status bar: "magnification-… · friction-…" or "uncalibrated".
std::string calibrationStatusText(const nlohmann::json& doc);

/// Current UTC time as "YYYY-MM-DDTHH:MM:SSZ".
std::string utcNowIso();
/// A new id: "<kind>-<compact date>-<4 hex digits from salt>", unique within a profile once
/// applyCalibration() has checked it.
std::string newCalibrationId(const std::string& kind, const std::string& dateUtc, unsigned salt);

/// Writes `record.values` into `doc`, fills record.previous/replaces (and id/date when empty),
/// appends it to the history as active (the previous active record of its kind becomes
/// superseded) and returns the record as stored. `doc` must be at kProfileSchemaVersion
/// (migrateProfile()). Errors: IoErrc::BadRecord (no kind, no values, a value key that is not a
/// dotted path into objects), IoErrc::DuplicateId.
Result<CalibrationRecord> applyCalibration(nlohmann::json& doc, CalibrationRecord record);
/// Undoes the active calibration of `kind`: writes its previous values back, marks it withdrawn
/// and re-activates the record it replaced (or none). Returns the withdrawn record.
/// Error IoErrc::NoActiveCalibration when `kind` has none.
Result<CalibrationRecord> restorePreviousCalibration(nlohmann::json& doc, const std::string& kind);

/// Value at dotted key `key` ("optics.inv_magnification") in `doc`, or null when absent.
nlohmann::json profileValue(const nlohmann::json& doc, const std::string& key);

}  // namespace mtp
