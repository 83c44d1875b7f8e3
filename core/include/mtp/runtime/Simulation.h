#pragma once
// Runs a closed loop on the virtual clock (deterministic, as fast as the CPU allows): what tests,
// `mtp simulate` and calibration use. Same seed and config → identical summary.

#include <functional>

#include "mtp/base/Result.h"
#include "mtp/io/Setup.h"
#include "mtp/runtime/FrameSample.h"
#include "mtp/runtime/RunConfig.h"
#include "mtp/runtime/RunSummary.h"
#include "mtp/runtime/TickSample.h"

namespace mtp {

/// Optional observers of a simulated run (called on the caller's thread).
struct SimulationObservers {
  std::function<void(const TickSample&)> tick;
  std::function<void(const FrameSample&)> frame;
  /// Called every tick with the tick index; return true to e-stop the run (tests, Ctrl-C). The
  /// stage is then simulated for eStopSimulateS more under zero drive (its stop is measured:
  /// RunSummary::eStop*) and the run ends.
  std::function<bool(std::uint64_t)> eStopAt;
  /// Called every tick with the tick index; return true to stop the run (drive to zero, ends as
  /// stopped: SIGTERM, a failed recording).
  std::function<bool(std::uint64_t)> stopAt;
  double eStopSimulateS = 5.0;
};

/// Runs `config` to completion on the virtual clock. Errors: configuration / path limits.
Result<RunSummary> runSimulation(const Setup& setup, const RunConfig& config, const SimulationObservers& obs = {});

}  // namespace mtp
