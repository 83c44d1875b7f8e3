#pragma once
// Runs calibration work off the GUI thread: one job at a time on a std::jthread (preflight, or a
// whole procedure through runCalibration), results delivered back on the GUI thread by queued
// calls. cancel() requests a stop; the procedure then aborts (drive 0) on the worker thread. The
// destructor cancels and joins, so closing a wizard always leaves the hardware stopped.
// A run job can be recorded (CalibrationRunFile, the code path of `mtp calibrate --run-file`): the
// file is opened on the worker thread before the procedure moves anything and closed with the
// outcome; a file that cannot be created fails the job before any motion (no session unrecorded).
// Thread: construct, start, cancel and read results on the GUI thread.

#include <QObject>
#include <QString>
#include <atomic>
#include <filesystem>
#include <memory>
#include <optional>
#include <stop_token>
#include <thread>
#include <vector>

#include "mtp/base/Result.h"
#include "mtp/calib/CalibrationProcedure.h"
#include "mtp/calib/CalibrationRunFile.h"
#include "mtp/io/Setup.h"

namespace mtp {

/// Where and how a run job is recorded.
struct CalibrationRecording {
  std::filesystem::path file;
  CalibrationRunInfo info;
  Setup setup;  ///< the profile recorded as provenance
};

/// Worker thread of the calibration wizards (see the file comment).
class CalibrationWorker : public QObject {
  Q_OBJECT
 public:
  explicit CalibrationWorker(QObject* parent = nullptr);
  ~CalibrationWorker() override;

  /// Runs procedure.preflight() on the worker; emits preflightDone. False while busy.
  bool startPreflight(CalibrationProcedure* procedure);
  /// Runs the whole procedure (preflight again, start, steps); emits progress and runDone. False
  /// while busy. With `recording`, the session is recorded into recording->file.
  bool startRun(CalibrationProcedure* procedure, std::optional<CalibrationRecording> recording = std::nullopt);
  /// Requests a stop of the running job (the procedure aborts and stops the stage).
  void cancel();
  /// Blocks (GUI thread) until the job has finished, then delivers its result; for tests and close.
  void waitIdle();
  bool busy() const { return busy_; }

  const std::vector<PreflightCheck>& checks() const { return checks_; }
  /// Result of the last run (empty before any).
  const std::optional<Result<CalibrationReport>>& result() const { return result_; }
  /// Run file of the last recorded run ("" when it was not recorded) and the recording error ("" = none).
  const QString& runFile() const { return runFile_; }
  const QString& runFileError() const { return runFileError_; }

 signals:
  void preflightDone();
  void progress(double fraction, const QString& phase);
  void runDone(bool ok);

 private:
  void finishJob();

  std::jthread thread_;
  bool busy_ = false;
  std::vector<PreflightCheck> checks_;
  std::optional<Result<CalibrationReport>> result_;
  QString runFile_;
  QString runFileError_;
  // Written by the worker, read on the GUI thread after the job has been joined.
  std::vector<PreflightCheck> pendingChecks_;
  std::optional<Result<CalibrationReport>> pendingResult_;
  bool pendingIsRun_ = false;
  std::string pendingRunFile_;
  std::string pendingRunFileError_;
  std::shared_ptr<std::atomic<bool>> alive_ = std::make_shared<std::atomic<bool>>(true);
};

}  // namespace mtp
