#pragma once
// The time base of a Bench: the monotonic clock of the host (real-time pacing), a drive's own
// control period (Pacing::Device), or the simulation's virtual clock. The loop asks it for the next
// tick with waitUntil(t); a virtual clock advances the simulated world (plant, camera scene) to t
// instead of sleeping. All times are ns on one monotonic time base (DESIGN.md "Threads and time").
// Thread: the control thread calls waitUntil(); nowNs() may be called from any thread.

#include <cstdint>

namespace mtp {

/// What waitUntil() found.
struct ClockWait {
  std::int64_t nowNs = 0;   ///< time when it returned (≥ the requested time unless timedOut)
  std::int64_t missed = 0;  ///< whole periods that passed after the requested time (late wake-up)
  bool timedOut = false;    ///< Device pacing: no device frame came in time (link loss)
};

/// Time base of a bench.
class BenchClock {
 public:
  virtual ~BenchClock() = default;
  /// Current time, ns.
  virtual std::int64_t nowNs() const = 0;
  /// Returns at (or as soon as possible after) tNs; periodNs sizes `missed`. Never throws.
  virtual ClockWait waitUntil(std::int64_t tNs, std::int64_t periodNs) = 0;
};

}  // namespace mtp
