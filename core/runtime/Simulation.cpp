#include "mtp/runtime/Simulation.h"

#include "mtp/runtime/LoopCore.h"
#include "mtp/runtime/RunBench.h"
#include "mtp/sim/SimulatedBench.h"

namespace mtp {

Result<RunSummary> runSimulation(const Setup& setup, const RunConfig& config, const SimulationObservers& obs) {
  auto sim = makeRunBench(setup, config, false);
  if (!sim.ok()) return sim.error();
  const Bench bench = (*sim)->bench();
  auto core = LoopCore::create(setup, config, bench, sim->get(), true);
  if (!core.ok()) return core.error();
  LoopCore& c = **core;
  if (obs.tick) c.onTick(obs.tick);
  if (obs.frame) c.onFrame(obs.frame);
  std::uint64_t k = 0;
  std::int64_t eStopEndNs = -1;
  while (!c.done()) {
    if (eStopEndNs < 0 && obs.eStopAt && obs.eStopAt(k)) {
      // The stage keeps being simulated under zero drive, so that its stop can be measured.
      c.eStop();
      eStopEndNs = c.nowNs() + static_cast<std::int64_t>(obs.eStopSimulateS * 1e9);
    }
    if (obs.stopAt && obs.stopAt(k)) c.stop();
    if (eStopEndNs >= 0 && c.nowNs() >= eStopEndNs) c.stop();
    (void)bench.clock->waitUntil(c.nowNs(), c.periodNs());
    c.tick();
    ++k;
  }
  RunSummary s = c.summary();
  if (eStopEndNs >= 0) s.eStopS = static_cast<double>(eStopEndNs) * 1e-9 - obs.eStopSimulateS;
  return s;
}

}  // namespace mtp
