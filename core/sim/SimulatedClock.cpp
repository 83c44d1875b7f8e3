#include "mtp/sim/SimulatedClock.h"

namespace mtp {

ClockWait SimulatedClock::waitUntil(std::int64_t tNs, std::int64_t periodNs) {
  ClockWait w;
  if (realTime_) w = wall_.waitUntil(tNs, periodNs);
  // The plant is integrated in its own periods up to t (it never runs ahead of the loop).
  while (stage_.timeNs() + stage_.periodNs() <= tNs) stage_.advance();
  if (!realTime_) w.nowNs = tNs;
  return w;
}

}  // namespace mtp
