#pragma once
// Result of a finished run (the JSON summary of `mtp simulate`).

#include <cstdint>
#include <limits>
#include <vector>

#include "mtp/runtime/RunState.h"

namespace mtp {

/// Figures of merit of one run. Deviations: distance of the *true* stage position (geometric errors
/// included) from the desired path polyline, µm.
struct RunSummary {
  /// Over the path (path time < its duration), until the run finished or faulted.
  double maxDevUm = 0;
  double rmsDevUm = 0;
  /// Largest deviation after the path's end while the run settled (|error| < 1 µm or the settle
  /// time): a path that ends at speed overshoots its end point. Apart from maxDevUm, which would
  /// otherwise depend on whether one tick's error crossed the settle threshold.
  double settleDevUm = 0;
  double completionS = 0;  ///< run time until the path end was reached and settled
  bool completed = false;
  double fTpHz = 0;  ///< measured target update rate
  double fVbHz = 0;  ///< measured vision feedback rate
  /// RMS of ē = x̄ − (x̂ + d̄) (eq. 6.16–6.18), planar, µm; NaN when the run had no truth to
  /// compute it (encoder feedback, a hardware stage or camera)
  double predictorErrorRmsUm = std::numeric_limits<double>::quiet_NaN();
  int velocityStops = 0;  ///< times the stage stopped (speed < 5 % of the plan's mean speed)
                          ///< where the plan moves (> 20 % of its mean speed), Fig 6.16 (b)
  std::vector<Fault> faults;
  RunState finalState = RunState::Idle;
  std::uint64_t ticks = 0;         ///< control ticks executed (missed ones: missedTicks)
  std::uint64_t frames = 0;        ///< measurements delivered
  std::uint64_t codesDecoded = 0;  ///< digital code: frames whose code was read
  std::uint64_t parityErrors = 0;  ///< digital code: frames rejected by parity
  double jitterMedianUs = 0;       ///< tick lateness, real-time / device pacing only, µs
  double jitterP99Us = 0;
  double jitterMaxUs = 0;
  std::uint64_t missedTicks = 0;  ///< control periods skipped after late wake-ups (never replayed)
  bool realtimePriority = false;  ///< the control thread got SCHED_FIFO
  bool memoryLocked = false;      ///< mlockall succeeded
  bool eStopped = false;          ///< an e-stop latched during the run
  double eStopS = 0;              ///< run time of the e-stop, s
  double eStopStopMs = 0;         ///< e-stop → every axis below 1 µm/s (1 µrad/s for θ) for good, ms
  double eStopTravelUm = 0;       ///< distance moved from the e-stop to the end of the record, µm
  bool operator==(const RunSummary&) const = default;
};

}  // namespace mtp
