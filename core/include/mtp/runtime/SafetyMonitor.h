#pragma once
// The safety layer of a run: one table of rules, each a named Fault with the states it is checked
// in and its test on one tick's inputs. A fault zeroes the drive (the loop stops the stage) and is
// kept in the run's faults. Travel and the drive's own fault bits are checked at all times —
// running, paused, jogging and with an e-stop latched; the loop-quality rules (following error,
// vision loss, vision/encoder mismatch) while the loop drives (running or paused).
// A value-type block: check() never allocates or throws. Units: µm, rad, ns.

#include <array>
#include <cstdint>

#include "mtp/command/PathPlan.h"
#include "mtp/runtime/RunConfig.h"
#include "mtp/runtime/RunState.h"

namespace mtp {

/// One tick's view of the loop, for the rules.
struct SafetyInputs {
  bool driving = false;                          ///< running or paused, no e-stop latched
  std::array<double, 2> errorUm{0, 0};           ///< control error X, Y (µm)
  std::array<double, 3> encoder{0, 0, 0};        ///< encoder axis positions (µm, µm, rad) from the start
  std::uint32_t stageFaults = 0;                 ///< StageReadout::faults
  bool visionFeedback = false;                   ///< the loop closes through the camera (not ideal vision)
  std::int64_t sinceValidNs = 0;                 ///< time since the last valid measurement
  double blindTravelUm = 0;                      ///< encoder X/Y distance from where the last valid
                                                 ///< measurement arrived (µm)
  std::array<double, 2> visionPositionUm{0, 0};  ///< axis position behind the vision feedback
  std::uint64_t consecutiveMissed = 0;           ///< control periods missed in a row (pacing)
};

/// Fixed limits of the rules (from the run's SafetyLimits and rates).
struct SafetyRules {
  SafetyLimits limits;
  double visionLossS = 0;            ///< effective vision-loss time (≥ 3 vision periods + latency), 0 = off
  std::uint64_t maxMissedTicks = 0;  ///< consecutive missed periods that fault (0 = off)
  double visionLossUm = 0;           ///< effective blind-travel distance, µm, 0 = off

  /// What a hardware camera's frame may come later than its nominal latency on a loaded host and
  /// still be a working camera, s: GigE Vision frames arrive 2–5 ms late with tails to 17 ms
  /// (issue #16), and a free-running camera's exposures are not aligned with the loop's.
  static constexpr double kHardwareCameraTailS = 0.017;

  /// The rules of a run on `relative` (its path from the start): the vision-loss time is never
  /// below three vision periods + latency + 0.1 s, and the blind-travel distance never below what
  /// the path's fastest segment covers in two vision periods + latency (+ kHardwareCameraTailS
  /// with a hardware camera, RunConfig::cameraSource).
  static SafetyRules forRun(const RunConfig& config, const PathPlan& relative);
};

/// Checks the rules every tick.
class SafetyMonitor {
 public:
  explicit SafetyMonitor(const SafetyRules& rules) : rules_(rules) {}
  /// Bit set of the faults that fire on `in` (bit i = Fault(i)).
  std::uint32_t check(const SafetyInputs& in) const;
  const SafetyRules& rules() const { return rules_; }
  static constexpr std::uint32_t bit(Fault f) { return 1u << static_cast<int>(f); }

 private:
  SafetyRules rules_;
};

}  // namespace mtp
