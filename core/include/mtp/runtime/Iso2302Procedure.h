#pragma once
// The ISO 230-2 bidirectional positioning test of one axis as one run of the loop, shared by
// `mtp iso230` (virtual clock) and the workbench's Calibration → ISO 230-2 positioning test (a
// RunSession on the bench in use). create() turns the plan into the run: the standard's linear cycle
// (analysis/Iso2302Cycle: overrun, targets ↑, overrun, targets ↓, n times; the other axis at 0) as
// one point-to-point path at the traverse speed, after a first dwell at the start (warm-up: the loop
// and its predictor settle), dwelling at every stop; hybrid protocol. The caller runs config() and
// feeds every tick to onTick(); finish() matches the dwells (Iso2302DwellFinder) to the cycle's
// stops in order (a dwell elsewhere, e.g. the warm-up, is skipped; every stop must be found) and
// evaluates the vision deviations (with the instrument's contributions to U) and the truth's
// (analysis/Iso2302). One thread at a time (the run's observer thread, or the GUI's drain).

#include <cstddef>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "mtp/analysis/Iso2302.h"
#include "mtp/analysis/Iso2302Cycle.h"
#include "mtp/base/Result.h"
#include "mtp/runtime/Iso2302DwellFinder.h"
#include "mtp/runtime/RunConfig.h"
#include "mtp/runtime/RunSummary.h"
#include "mtp/runtime/TickSample.h"

namespace mtp {

/// What the test measures and how (µm, s).
struct Iso2302Plan {
  int axis = 0;                   ///< 0 = X, 1 = Y
  std::vector<double> targetsUm;  ///< P_i from the run's start, any order (≥ 2, distinct)
  int repeats = 5;                ///< approaches per target and direction (ISO 230-2: 5; ≥ 2)
  double dwellS = 1.0;            ///< dwell at each stop (its last half is measured), > 0
  double speedUmS = 1000;         ///< traverse speed, > 0 and ≤ safety.max_speed_um_s
  double overrunUm = 100;         ///< overrun beyond the end targets before reversing, > 0
  Iso2302Instrument instrument;   ///< the measuring instrument's contributions to U
};

/// Where the cycle is: stops reached so far and the stop being approached.
struct Iso2302Progress {
  std::size_t reached = 0;  ///< stops of the cycle reached (0 … stops)
  std::size_t stops = 0;    ///< stops in the cycle
  int target = -1;          ///< target index (ascending, 0-based) of the stop being approached; −1 overrun
  int targets = 0;          ///< m
  int repeat = 0;           ///< cycle j being run (0-based)
  int repeats = 0;          ///< n
  int direction = 0;        ///< +1 ↑, −1 ↓, 0 overrun
};

/// The test's result.
struct Iso2302Outcome {
  bool ok = false;
  std::string error;  ///< why not ok: a stop not reached, the run's faults, the evaluation's refusal
  Iso2302Measurements vision, truth;
  Iso2302Result visionResult, truthResult;  ///< valid when ok
  /// The run file's "iso230_2" parameters record (axis, targets_um, vision/truth up/down,
  /// instrument, result_vision when ok): what widgets/ReportBuilder reads.
  nlohmann::json record;
  /// ok, axis, targets_um, repeats, stops, ticks, faults, instrument, vision/truth (resultJson), error.
  nlohmann::json json;
};

/// One ISO 230-2 test (see the file comment).
class Iso2302Procedure {
 public:
  /// Checks `plan` against `base`'s safety limits (travel with the overrun, speed, the cycle's
  /// duration, the sampled path's limits) and builds the run on `base` (its path and protocol
  /// replaced). Error "iso230_input" naming the field: the cycle's refusals (Iso2302Cycle.h), an
  /// axis other than 0/1, a dwell or speed ≤ 0, a stop beyond the travel, a speed above the stage's,
  /// a cycle longer than a run may last, a path outside the limits.
  static Result<Iso2302Procedure> create(const Iso2302Plan& plan, const RunConfig& base);

  const Iso2302Plan& plan() const { return plan_; }
  /// The run to make: `base` with the cycle's path (named "iso230-x-MxN") and the hybrid protocol.
  const RunConfig& config() const { return config_; }
  const std::vector<Iso2302Stop>& cycle() const { return cycle_; }
  /// The path's duration (warm-up, traverses and dwells), s.
  double durationS() const { return config_.path.durationS(); }
  /// The run file's provenance parameters: source, axis, targets_um, repeats, dwell_s, speed_um_s,
  /// overrun_um, vision, feedback, geometric_errors, seed, instrument, run_config.
  nlohmann::json parameters(const std::string& source) const;

  /// Every tick of the run, in order.
  void onTick(const TickSample& t);
  Iso2302Progress progress() const;
  /// Evaluates the test after the run's last tick (`summary`: its faults and ticks).
  Iso2302Outcome finish(const RunSummary& summary);

  /// An Iso2302Result as JSON: E_up … A as {value_um, U_um, at_um, to_um}, k, per_target.
  static nlohmann::json resultJson(const Iso2302Result& r);
  /// "X" or "Y".
  static const char* axisName(int axis) { return axis == 1 ? "Y" : "X"; }

 private:
  Iso2302Procedure(Iso2302Plan plan, RunConfig config, std::vector<Iso2302Stop> cycle, std::size_t minTicks);
  Iso2302Plan plan_;
  RunConfig config_;
  std::vector<Iso2302Stop> cycle_;
  std::vector<double> sortedTargets_;
  Iso2302DwellFinder finder_;
  std::size_t reached_ = 0;
};

}  // namespace mtp
