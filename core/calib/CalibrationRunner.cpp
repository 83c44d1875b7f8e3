#include "mtp/calib/CalibrationRunner.h"
#include "mtp/calib/CalibErrc.h"

namespace mtp {

std::string failedChecks(const std::vector<PreflightCheck>& checks) {
  std::string s;
  for (const auto& c : checks)
    if (!c.ok) s += (s.empty() ? "" : "; ") + c.name + ": " + c.message;
  return s;
}

Result<CalibrationReport> runCalibration(CalibrationProcedure& procedure, std::stop_token stop,
                                         const RunnerOptions& options) {
  using R = Result<CalibrationReport>;
  const auto checks = procedure.preflight();
  if (options.onPreflight) options.onPreflight(checks);
  if (const std::string failed = failedChecks(checks); !failed.empty()) {
    procedure.abort();
    return R::fail(CalibErrc::PreflightFailed, "preflight failed, nothing moved: " + failed);
  }
  if (auto s = procedure.start(); !s) {
    procedure.abort();
    return s.error();
  }
  const int every = options.progressEvery > 0 ? options.progressEvery : 1;
  for (long long i = 0; i < options.maxSteps; ++i) {
    if (stop.stop_requested()) {
      procedure.abort();
      return R::fail(CalibErrc::Cancelled, "cancelled at " + procedure.phase() + "; the stage is stopped");
    }
    auto done = procedure.step();
    if (!done) {
      procedure.abort();
      return done.error();
    }
    if (options.onProgress && (*done || i % every == 0))
      options.onProgress({*done ? 1.0 : procedure.progress(), procedure.phase()});
    if (*done) return procedure.report();
  }
  procedure.abort();
  return R::fail(CalibErrc::StepLimit,
                 procedure.kind() + " did not finish within " + std::to_string(options.maxSteps) + " steps");
}

}  // namespace mtp
