#pragma once
// Error codes of profiles, run files and output files (DESIGN.md "Errors"). Each value's stable snake_case name
// is what JSON output and logs carry (Error::name()); the message says the rest.

#include "mtp/base/ErrorCode.h"

namespace mtp {

/// Error codes of profiles, run files and output files.
enum class IoErrc {
  BadProfile = 1,
  BadRecord,
  DuplicateId,
  NoActiveCalibration,
  OutputExists,
  OutputRefused,
  OutputWrite,
  RunFileBusy,
  RunFileDamaged,
  RunFileExists,
  RunFileForeign,
  RunFileMissing,
  RunFileNewer,
  RunFileNotSqlite,
  RunFileOpen,
  RunFileRefused,
  RunFileWrite,
  UnknownCalibrationId,
};

template <>
struct ErrcTable<IoErrc> {
  static constexpr const char* kArea = "io";
  static constexpr ErrcName<IoErrc> kNames[] = {
      {IoErrc::BadProfile, "bad_profile"},          {IoErrc::BadRecord, "bad_record"},
      {IoErrc::DuplicateId, "duplicate_id"},        {IoErrc::NoActiveCalibration, "no_active_calibration"},
      {IoErrc::OutputExists, "output_exists"},      {IoErrc::OutputRefused, "output_refused"},
      {IoErrc::OutputWrite, "output_write"},        {IoErrc::RunFileBusy, "run_file_busy"},
      {IoErrc::RunFileDamaged, "run_file_damaged"}, {IoErrc::RunFileExists, "run_file_exists"},
      {IoErrc::RunFileForeign, "run_file_foreign"}, {IoErrc::RunFileMissing, "run_file_missing"},
      {IoErrc::RunFileNewer, "run_file_newer"},     {IoErrc::RunFileNotSqlite, "run_file_not_sqlite"},
      {IoErrc::RunFileOpen, "run_file_open"},       {IoErrc::RunFileRefused, "run_file_refused"},
      {IoErrc::RunFileWrite, "run_file_write"},     {IoErrc::UnknownCalibrationId, "unknown_calibration_id"},
  };
};

static_assert(errcTableIsValid<IoErrc>());

}  // namespace mtp
