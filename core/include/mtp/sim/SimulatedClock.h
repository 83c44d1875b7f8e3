#pragma once
// The simulated bench's clock: waitUntil(t) integrates the simulated stage in control periods up
// to t. Virtual: returns at once (deterministic, as fast as the CPU allows). Real time: sleeps on
// the monotonic clock until t first (hw/MonotonicClock), then integrates, so the plant keeps up
// with the wall clock. Thread: the control thread.

#include "mtp/hw/BenchClock.h"
#include "mtp/hw/MonotonicClock.h"
#include "mtp/sim/SimulatedStage.h"

namespace mtp {

/// Clock of a SimulatedBench.
class SimulatedClock final : public BenchClock {
 public:
  SimulatedClock(SimulatedStage& stage, bool realTime) : stage_(stage), realTime_(realTime) {}
  std::int64_t nowNs() const override { return realTime_ ? wall_.nowNs() : stage_.timeNs(); }
  ClockWait waitUntil(std::int64_t tNs, std::int64_t periodNs) override;
  bool realTime() const { return realTime_; }

 private:
  SimulatedStage& stage_;
  bool realTime_;
  MonotonicClock wall_;
};

}  // namespace mtp
