#pragma once
// The simulated bench of a closed-loop run (the only place runs construct one): its truth from the
// run's config and the profile
// (SimulationTruth::forRuns, plus the stage's geometric errors when the run asks for them: the
// profile's "stage.geometric_errors", else demonstration values larger than typical() so that an
// encoder loop visibly shows them, ≈ 15 µm over the 3 mm hysteresis path).

#include <memory>
#include "mtp/base/Result.h"
#include "mtp/io/Setup.h"
#include "mtp/runtime/RunConfig.h"

#include "mtp/sim/SimulatedBench.h"
#include "mtp/sim/SimulationTruth.h"

namespace mtp {

/// The truth of a run's simulated bench (the profile's sections are validated by its codec).
Result<SimulationTruth> runSimulationTruth(const Setup& setup, const RunConfig& config);
/// The run's simulated bench: that truth, and an LCD drawing the run's target (with the offset
/// code for the digital-code protocol). `realTime`: its clock sleeps on the monotonic clock.
Result<std::unique_ptr<SimulatedBench>> makeRunBench(const Setup& setup, const RunConfig& config, bool realTime);

}  // namespace mtp
