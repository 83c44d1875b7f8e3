#pragma once
// The host's monotonic clock as a BenchClock: waitUntil() is an absolute sleep
// (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME)), so a tick's lateness never accumulates into
// the next; a late wake-up reports the whole periods it missed (never replayed by the loop).
// Thread: any; nowNs() is std::chrono::steady_clock in ns.

#include "mtp/hw/BenchClock.h"

namespace mtp {

/// Real-time pacing on the host clock.
class MonotonicClock final : public BenchClock {
 public:
  std::int64_t nowNs() const override;
  ClockWait waitUntil(std::int64_t tNs, std::int64_t periodNs) override;
};

}  // namespace mtp
