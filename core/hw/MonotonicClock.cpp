#include "mtp/hw/MonotonicClock.h"

#include <time.h>

#include <cerrno>
#include <chrono>

namespace mtp {

std::int64_t MonotonicClock::nowNs() const {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

ClockWait MonotonicClock::waitUntil(std::int64_t tNs, std::int64_t periodNs) {
  // steady_clock is CLOCK_MONOTONIC on Linux: the absolute sleep wakes at tNs on the same base.
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(tNs / 1'000'000'000);
  ts.tv_nsec = static_cast<long>(tNs % 1'000'000'000);
  if (tNs > nowNs()) {
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
    }
  }
  ClockWait w;
  w.nowNs = nowNs();
  if (periodNs > 0 && w.nowNs > tNs) w.missed = (w.nowNs - tNs) / periodNs;
  return w;
}

}  // namespace mtp
