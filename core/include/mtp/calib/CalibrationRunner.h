#pragma once
// Runs a CalibrationProcedure to its end on the calling thread: preflight (refuses to move when a
// check fails), start, step until done; a stop request (std::stop_token) or a failing step aborts
// the procedure, which leaves the stage stopped (drive 0). The CLI calls it directly, the wizards
// from a worker thread.

#include <functional>
#include <stop_token>
#include <string>
#include <vector>

#include "mtp/base/Result.h"
#include "mtp/calib/CalibrationProcedure.h"

namespace mtp {

/// Progress as reported to the caller (from the running thread).
struct RunnerProgress {
  double fraction = 0;
  std::string phase;
  bool operator==(const RunnerProgress&) const = default;
};

/// Options of runCalibration.
struct RunnerOptions {
  /// Called every `progressEvery` steps and at the end (from the running thread).
  std::function<void(const RunnerProgress&)> onProgress;
  int progressEvery = 50;
  /// Called with the preflight results before any motion (the wizard shows them).
  std::function<void(const std::vector<PreflightCheck>&)> onPreflight;
  /// Upper bound on steps (guards against a procedure that never finishes).
  long long maxSteps = 50'000'000;
};

/// Preflight → start → steps → report. Errors: CalibErrc::PreflightFailed (message lists the failing
/// checks), CalibErrc::Cancelled, CalibErrc::StepLimit, or the procedure's own error; every error path has called
/// procedure.abort().
Result<CalibrationReport> runCalibration(CalibrationProcedure& procedure, std::stop_token stop,
                                         const RunnerOptions& options = {});

/// "name: message; name: message" of the failing checks ("" when all pass).
std::string failedChecks(const std::vector<PreflightCheck>& checks);

}  // namespace mtp
