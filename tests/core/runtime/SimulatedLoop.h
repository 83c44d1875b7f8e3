#pragma once
// Test helper: a LoopCore on its own simulated bench, stepped on the virtual clock as
// runSimulation() does (the bench's clock advances the plant to each tick's time first).

#include <memory>

#include "mtp/runtime/LoopCore.h"
#include "mtp/runtime/RunBench.h"
#include "mtp/sim/SimulatedBench.h"

namespace mtp::testing_support {

/// A simulated bench and the loop on it.
struct SimulatedLoop {
  std::unique_ptr<SimulatedBench> sim;
  std::unique_ptr<LoopCore> core;

  static Result<SimulatedLoop> create(const Setup& setup, const RunConfig& config) {
    auto sim = makeRunBench(setup, config, false);
    if (!sim.ok()) return sim.error();
    SimulatedLoop l;
    l.sim = std::move(sim).value();
    auto core = LoopCore::create(setup, config, l.sim->bench(), l.sim.get(), true);
    if (!core.ok()) return core.error();
    l.core = std::move(core).value();
    return l;
  }
  void tick() {
    (void)sim->clock().waitUntil(core->nowNs(), core->periodNs());
    core->tick();
  }
  bool done() const { return core->done(); }
  LoopCore* operator->() { return core.get(); }
};

}  // namespace mtp::testing_support
