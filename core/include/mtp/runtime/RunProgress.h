#pragma once
// Live progress of a run, polled by the GUI / CLI (a snapshot; copy).

#include <cstdint>
#include <vector>

#include "mtp/runtime/RunState.h"

namespace mtp {

/// Snapshot of a run's progress and health.
struct RunProgress {
  RunState state = RunState::Idle;
  std::vector<Fault> faults;
  double fractionDone = 0;    ///< path progress 0..1
  double etaS = 0;            ///< estimated remaining time (run time), s
  double elapsedS = 0;        ///< run time (virtual or wall)
  std::uint64_t ticks = 0;    ///< control ticks executed
  double controlRateHz = 0;   ///< measured tick rate
  double jitterMedianUs = 0;  ///< tick lateness vs. schedule (real-time pacing), µs
  double jitterP99Us = 0;
  double jitterMaxUs = 0;
  double cameraFps = 0;              ///< frames captured per second
  double fVbHz = 0;                  ///< measurements delivered per second
  double fTpHz = 0;                  ///< target updates per second
  std::uint64_t droppedSamples = 0;  ///< samples lost because the GUI queue was full
  bool jogging = false;              ///< a jog axis is moving (LoopCore::jog)
  std::uint64_t jogCommands = 0;     ///< jog commands the loop has taken (jog, jogStop, setJogLimits)
  bool operator==(const RunProgress&) const = default;
};

}  // namespace mtp
