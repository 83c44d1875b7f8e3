#pragma once
// The BenchClock of a StageLink drive (Pacing::Device): the device owns the clock. waitUntil(t)
// returns when the ENCODER frame of the period at t has arrived (its sample time, derived from the
// device's device_time_us, is within half a period of t); a frame later than t reports the whole
// periods missed (skipped by the loop, never replayed); no frame for the drive's link-loss time
// (StageLinkOptions::linkLossPeriods), or a link that hung up, returns timedOut (the run faults
// "stage_link"). nowNs() is the sample time of the newest frame, on the host's monotonic time base
// (steady_clock ns): the device's µs unwrapped modulo 2³² plus the offset fixed at the first frame.
// Thread: the control thread calls waitUntil(); nowNs() any thread.

#include "mtp/hw/BenchClock.h"

namespace mtp {

class StageLinkDriver;

/// Device-paced clock of one StageLinkDriver (owned by it).
class StageLinkClock final : public BenchClock {
 public:
  explicit StageLinkClock(StageLinkDriver& driver) : driver_(driver) {}
  std::int64_t nowNs() const override;
  ClockWait waitUntil(std::int64_t tNs, std::int64_t periodNs) override;

 private:
  StageLinkDriver& driver_;
};

}  // namespace mtp
