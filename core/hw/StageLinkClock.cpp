#include "mtp/hw/StageLinkClock.h"

#include "mtp/hw/StageLinkDriver.h"

namespace mtp {

std::int64_t StageLinkClock::nowNs() const { return driver_.newestFrameNs(); }

ClockWait StageLinkClock::waitUntil(std::int64_t tNs, std::int64_t periodNs) {
  return driver_.waitFrame(tNs, periodNs);
}

}  // namespace mtp
