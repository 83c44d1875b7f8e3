#include "mtp/runtime/Simulation.h"

#include "mtp/runtime/LoopCore.h"

namespace mtp {

Result<RunSummary> runSimulation(const Setup& setup, const RunConfig& config, const SimulationObservers& obs) {
  auto core = LoopCore::create(setup, config, true);
  if (!core.ok()) return core.error();
  LoopCore& c = **core;
  if (obs.tick) c.onTick(obs.tick);
  if (obs.frame) c.onFrame(obs.frame);
  std::uint64_t k = 0;
  while (!c.done()) {
    if (obs.eStopAt && obs.eStopAt(k)) {
      c.eStop();
      break;
    }
    if (obs.stopAt && obs.stopAt(k)) c.stop();
    c.tick();
    ++k;
  }
  return c.summary();
}

}  // namespace mtp
