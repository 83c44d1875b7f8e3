#pragma once
// The run file (.mtprun) of one calibration session, shared by `mtp calibrate --run-file` and the
// calibration wizards. open() is called before the procedure moves anything, so a crash or kill
// leaves a readable file marked interrupted; record() closes it with the outcome:
//  - success: status success, the report's headline numbers (CalibrationReport::result) as the
//    run parameters, its summary lines as "info" events and the whole result as a
//    "calibration_result" event;
//  - cancelled: status aborted; any other error (preflight, step, limit): status failed; the
//    reason is "code: message".
// The procedure's phases may be recorded on the way (phase(), "phase" events, t_s from open()).
// Thread: one owner thread at a time (the worker thread in the wizards); not copyable.

#include <chrono>
#include <filesystem>
#include <memory>
#include <string>

#include "mtp/base/Result.h"
#include "mtp/calib/CalibrationFactory.h"
#include "mtp/calib/CalibrationReport.h"
#include "mtp/calib/CalibrationResults.h"
#include "mtp/io/RunFileWriter.h"
#include "mtp/io/Setup.h"

namespace mtp {

/// Who/what of a calibration run file (the rest of the provenance comes from the writer).
struct CalibrationRunInfo {
  std::string kind;  ///< "magnification", "friction", …
  bool simulated = true;
  std::string source;  ///< "mtp calibrate", "wizard", …
  std::string programVersion;
  std::string gitHash;
  nlohmann::json settings = nlohmann::json::object();  ///< the procedure's settings (parameters until the end)
  CalibrationConditions conditions;  ///< operator and environment: parameters "conditions" (when entered)
};

/// One calibration session's run file (see the file comment).
class CalibrationRunFile {
 public:
  /// Creates `file` (kind "calibration", path_name = info.kind, the profile of `setup` with its
  /// calibration ids). `overwrite` replaces an existing file. Errors from RunFileWriter::open.
  static Result<CalibrationRunFile> open(const std::filesystem::path& file, const CalibrationRunInfo& info,
                                         const Setup& setup, bool overwrite = false);
  CalibrationRunFile(CalibrationRunFile&&) noexcept = default;
  CalibrationRunFile& operator=(CalibrationRunFile&&) noexcept = default;
  ~CalibrationRunFile();  ///< without record(): the file stays marked interrupted

  /// Records a phase change of the running procedure ("phase" event; repeated phases are skipped).
  void phase(const std::string& name);
  /// Closes the file with the outcome of runCalibration(). Calling it twice returns the first result.
  Status record(const Result<CalibrationReport>& outcome);
  const std::filesystem::path& path() const { return path_; }

 private:
  CalibrationRunFile() = default;
  double elapsedS() const;
  std::unique_ptr<RunFileWriter> writer_;
  std::filesystem::path path_;
  nlohmann::json settings_;
  std::string lastPhase_;
  std::chrono::steady_clock::time_point start_;
};

/// `settings` as JSON (frames, repeats, axis, angles, cross_check; 0 = the procedure's default).
nlohmann::json calibrationSettingsJson(const CalibrationSettings& settings);

/// "calibration-<kind>-<yyyyMMdd-HHmmss-mmm UTC>.mtprun" in `dir`, made unique with a counter
/// when that name exists (two sessions in the same millisecond).
std::filesystem::path calibrationRunFileName(const std::filesystem::path& dir, const std::string& kind);

}  // namespace mtp
