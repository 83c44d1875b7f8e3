// `mtp iso230 [--profile P] [--axis x|y] --targets P1,P2,… [--repeats 5] [--dwell-s 1]
//  [--speed-um-s 1000] [--overrun-um 100] [--vision model|render|ideal] [--feedback vision|encoder]
//  [--geometric-errors on|off] [--seed N] [--scale-u-rel U] [--device-u-um U] [--out RUN.mtprun]`:
// the ISO 230-2 bidirectional positioning test of one axis on the simulated bench. The stage runs
// the standard's linear cycle (analysis/Iso2302Cycle: overrun, targets ↑, overrun, targets ↓, n
// times; other axis at 0) as one point-to-point path through runSimulation (virtual clock, hybrid
// protocol), after a first dwell at the start (warm-up), dwelling at every stop. At each measured
// stop the deviation is the mean over the last half of the dwell (ticks whose commanded position is
// the stop, with one LCD target: see DwellFinder) of
//   vision:  x_ref − x̄  (the position behind the vision measurement minus the command, LCD axes
//            = stage axes; the loop's error with its sign reversed, eq. 6.11), and
//   truth:   true stage position − target (the simulation's truth, beside the data path).
// Both sets go through analysis/Iso2302 (E↑/E↓/E, M, R↑/R↓/R, B, B̄, A↑/A↓/A with U, k = 2);
// --scale-u-rel and --device-u-um are the measuring instrument's contributions to U (default 0).
// Last stdout line: one JSON object. --out records the run (kind "iso230_2": ticks, frames, the
// deviations and results in the parameters) for `mtp report` (error-versus-position chart).
// Exit status: 0 done, 1 fault or incomplete cycle, 2 usage.
#include <cmath>
#include <sstream>

#include "CliSupport.h"
#include "CommandRegistry.h"
#include "mtp/analysis/Iso2302.h"
#include "mtp/analysis/Iso2302Cycle.h"
#include "mtp/command/PathGenerators.h"
#include "mtp/command/PathLimits.h"
#include "mtp/io/ProfileCalibration.h"
#include "mtp/io/RunFileWriter.h"
#include "mtp/io/RunReport.h"
#include "mtp/runtime/RunConfigProfile.h"
#include "mtp/runtime/RunRecorder.h"
#include "mtp/runtime/Simulation.h"

namespace mtp::cli {
namespace {

struct Options {
  std::string profile;
  std::string axis = "x";
  std::vector<double> targets;
  int repeats = 5;
  double dwellS = 1.0;
  double speedUmS = 1000;
  double overrunUm = 100;
  std::string vision = "model";
  std::string feedback = "vision";
  std::string geometric = "off";
  std::uint64_t seed = 1;
  double scaleURel = 0;
  double deviceUUm = 0;
  std::string out;
  bool overwrite = false;
};

/// A run of ticks with one constant commanded position (a dwell), the means over its last half.
struct Dwell {
  double positionUm = 0;
  double visionUm = 0;  // mean x_ref − x̄
  double truthUm = 0;   // mean true − commanded
  std::size_t ticks = 0;
};

/// Finds the dwells in the tick stream of one axis (see the file comment). Within a dwell the
/// host may change the LCD target (the hybrid protocol's look-ahead switches it up to one step
/// before the next move): the measurement uses the longest part with one target, so x̄ and x_ref
/// refer to the same target.
class DwellFinder {
 public:
  DwellFinder(int axis, std::size_t minTicks) : axis_(axis), minTicks_(minTicks) {}
  void onTick(const TickSample& t) {
    const double d = axis_ == 0 ? t.desired.x : t.desired.y;
    if (!vision_.empty() && d != position_) close();
    if (!vision_.empty() && !(t.target == target_)) {
      if (vision_.size() - segmentStart_ > bestEnd_ - bestStart_) {
        bestStart_ = segmentStart_;
        bestEnd_ = vision_.size();
      }
      segmentStart_ = vision_.size();
    }
    position_ = d;
    target_ = t.target;
    vision_.push_back(axis_ == 0 ? t.reference.x - t.measured.x : t.reference.y - t.measured.y);
    truth_.push_back(axis_ == 0 ? t.truth.x - t.desired.x : t.truth.y - t.desired.y);
  }
  /// Closes the last run; the dwells found, in time order.
  const std::vector<Dwell>& finish() {
    if (!vision_.empty()) close();
    return dwells_;
  }

 private:
  void close() {
    if (vision_.size() - segmentStart_ > bestEnd_ - bestStart_) {
      bestStart_ = segmentStart_;
      bestEnd_ = vision_.size();
    }
    if (bestEnd_ - bestStart_ >= minTicks_) {
      Dwell w;
      w.positionUm = position_;
      const std::size_t from = bestStart_ + (bestEnd_ - bestStart_) / 2;
      for (std::size_t k = from; k < bestEnd_; ++k) {
        w.visionUm += vision_[k];
        w.truthUm += truth_[k];
      }
      w.ticks = bestEnd_ - from;
      w.visionUm /= static_cast<double>(w.ticks);
      w.truthUm /= static_cast<double>(w.ticks);
      dwells_.push_back(w);
    }
    vision_.clear();
    truth_.clear();
    segmentStart_ = bestStart_ = bestEnd_ = 0;
  }
  int axis_;
  std::size_t minTicks_;
  double position_ = 0;
  TargetPlacement target_;
  std::size_t segmentStart_ = 0, bestStart_ = 0, bestEnd_ = 0;  // ticks of the current / longest one-target part
  std::vector<double> vision_, truth_;
  std::vector<Dwell> dwells_;
};

nlohmann::json quantity(const Iso2302Quantity& q) {
  return {{"value_um", q.value}, {"U_um", q.expandedUm}, {"at_um", q.atUm}, {"to_um", q.toUm}};
}

nlohmann::json resultJson(const Iso2302Result& r) {
  nlohmann::json perTarget = nlohmann::json::array();
  for (const auto& t : r.targets)
    perTarget.push_back({{"target_um", t.targetUm},
                         {"mean_up_um", t.meanUp},
                         {"mean_down_um", t.meanDown},
                         {"s_up_um", t.sUp},
                         {"s_down_um", t.sDown},
                         {"B_um", t.reversal},
                         {"R_um", t.repeat}});
  return {{"E_up", quantity(r.eUp)},
          {"E_down", quantity(r.eDown)},
          {"E", quantity(r.e)},
          {"M", quantity(r.m)},
          {"R_up", quantity(r.rUp)},
          {"R_down", quantity(r.rDown)},
          {"R", quantity(r.r)},
          {"B", quantity(r.b)},
          {"B_mean", quantity(r.bMean)},
          {"A_up", quantity(r.aUp)},
          {"A_down", quantity(r.aDown)},
          {"A", quantity(r.a)},
          {"k", Iso2302Result::kCoverage},
          {"per_target", perTarget}};
}

Runner setup(CLI::App& sub) {
  auto o = std::make_shared<Options>();
  sub.add_option("--profile", o->profile, "profile JSON (default: built-in default)");
  sub.add_option("--axis", o->axis, "axis under test: x|y")->check(CLI::IsMember({"x", "y"}));
  sub.add_option("--targets", o->targets, "target positions, µm (at least 2; comma or space separated)")
      ->required()
      ->delimiter(',');
  sub.add_option("--repeats", o->repeats, "approaches per target and direction (ISO 230-2: 5)")
      ->check(integerAtLeast(2));
  sub.add_option("--dwell-s", o->dwellS, "dwell at each stop, s (the last half is measured)")
      ->check(positiveNumber("s"));
  sub.add_option("--speed-um-s", o->speedUmS, "traverse speed, µm/s")->check(positiveNumber("µm/s"));
  sub.add_option("--overrun-um", o->overrunUm, "overrun beyond the end targets before reversing, µm")
      ->check(positiveNumber("µm"));
  sub.add_option("--vision", o->vision, "ideal|render|model")->check(CLI::IsMember({"ideal", "render", "model"}));
  sub.add_option("--feedback", o->feedback, "vision|encoder")->check(CLI::IsMember({"vision", "encoder"}));
  sub.add_option("--geometric-errors", o->geometric, "on|off")->check(CLI::IsMember({"on", "off"}));
  sub.add_option("--seed", o->seed, "random seed")->check(seedValidator());
  sub.add_option("--scale-u-rel", o->scaleURel, "instrument: relative standard uncertainty of its scale")
      ->check(nonNegativeNumber());
  sub.add_option("--device-u-um", o->deviceUUm, "instrument: standard uncertainty of one position, µm")
      ->check(nonNegativeNumber("µm"));
  sub.add_option("--out", o->out, "record the run: RUN.mtprun");
  sub.add_flag("--overwrite", o->overwrite, "replace an existing --out file");
  return [o] {
    const int axis = o->axis == "x" ? 0 : 1;
    auto cycle = iso2302Cycle(o->targets, o->repeats, o->overrunUm);
    if (!cycle.ok()) throw UsageError("--targets/--repeats/--overrun-um: " + cycle.error().message);
    if (!o->out.empty()) {
      if (!hasExtension(o->out, ".mtprun"))
        throw UsageError("--out must be a run file (.mtprun), got '" + o->out + "'");
      checkOutputFile("--out", o->out, o->overwrite, {{"--profile", o->profile}});
    }
    const Setup s = setupOrDefault(o->profile);
    RunConfig cfg = applyProfile(s);
    // Travel, speed and duration are checked before the plan is sampled (a far target would make
    // millions of points); the sampled plan is checked again below (acceleration, point count).
    const PathLimits& lim = cfg.safety.path;
    const double travel = axis == 0 ? lim.travelXUm : lim.travelYUm;
    double durationS = 2 * o->dwellS, fromUm = 0;
    for (const Iso2302Stop& st : *cycle) {
      if (std::abs(st.positionUm) > travel)
        throw UsageError("--targets: stop at " + formatExact(st.positionUm) + " µm (with the overrun) is beyond the " +
                         o->axis + " travel of ±" + formatExact(travel) + " µm from the start");
      durationS += std::abs(st.positionUm - fromUm) / o->speedUmS + o->dwellS;
      fromUm = st.positionUm;
    }
    if (o->speedUmS > lim.maxSpeedUmS)
      throw UsageError("--speed-um-s " + formatExact(o->speedUmS) + " is above the stage's " +
                       formatExact(lim.maxSpeedUmS) + " µm/s");
    if (durationS > lim.maxDurationS)
      throw UsageError("the test cycle would take " + formatExact(durationS) + " s, more than the " +
                       formatExact(lim.maxDurationS) + " s a run may last");
    // A first dwell at the start position lets the loop and its predictor settle before the cycle.
    std::vector<Pose2> poses{Pose2{0, 0, 0}};
    for (const Iso2302Stop& st : *cycle)
      poses.push_back(axis == 0 ? Pose2{st.positionUm, 0, 0} : Pose2{0, st.positionUm, 0});
    cfg.path = pointToPointPath(poses, o->speedUmS, o->dwellS);
    cfg.path.name = "iso230-" + o->axis + "-" + std::to_string(o->targets.size()) + "x" + std::to_string(o->repeats);
    if (Status st = checkPathLimits(cfg.path, cfg.safety.path); !st.ok())
      throw UsageError("the test cycle leaves the stage's limits: " + st.error().message);
    cfg.protocol = CommandProtocol::Hybrid;
    cfg.vision =
        o->vision == "ideal" ? VisionMode::Ideal : (o->vision == "render" ? VisionMode::Render : VisionMode::Model);
    cfg.feedback = o->feedback == "vision" ? FeedbackSource::Vision : FeedbackSource::Encoder;
    cfg.geometricErrors = o->geometric == "on";
    cfg.seed = o->seed;
    cfg.pacing = Pacing::VirtualClock;

    const nlohmann::json params = {{"source", "mtp iso230"},
                                   {"axis", o->axis},
                                   {"targets_um", o->targets},
                                   {"repeats", o->repeats},
                                   {"dwell_s", o->dwellS},
                                   {"speed_um_s", o->speedUmS},
                                   {"overrun_um", o->overrunUm},
                                   {"vision", o->vision},
                                   {"feedback", o->feedback},
                                   {"geometric_errors", o->geometric},
                                   {"seed", o->seed},
                                   {"run_config", RunRecorder::configJson(cfg)}};
    std::unique_ptr<RunFileWriter> writer;
    if (!o->out.empty()) {
      const RunProvenance p = RunRecorder::provenance(s, cfg, "iso230_2", MTP_VERSION, MTP_GIT_HASH, params);
      RunFileWriterOptions wo;
      wo.overwrite = o->overwrite;
      auto w = RunFileWriter::open(o->out, p, wo);
      if (!w.ok()) throw UsageError("--out: " + w.error().message);
      writer = std::move(*w);
    }

    DwellFinder finder(axis, static_cast<std::size_t>(0.5 * o->dwellS * cfg.controlHz));
    std::int64_t t0 = -1;
    const bool predictorError = cfg.feedback == FeedbackSource::Vision;
    SimulationObservers obs;
    obs.tick = [&](const TickSample& t) {
      if (t0 < 0) t0 = t.tNs;
      finder.onTick(t);
      if (writer) writer->appendTick(RunRecorder::toRecord(t, t0, predictorError));
    };
    obs.frame = [&](const FrameSample& f) {
      if (writer) writer->appendFrame(RunRecorder::toRecord(f, std::max<std::int64_t>(t0, 0)));
    };
    obs.stopAt = [&](std::uint64_t) { return writer && writer->failed(); };
    auto summary = runSimulation(s, cfg, obs);
    if (!summary.ok()) throw UsageError(summary.error().message);

    // Match the dwells to the cycle's stops, in order (a dwell elsewhere, e.g. a hold at the start,
    // is skipped); every stop must be found.
    const std::vector<Dwell>& dwells = finder.finish();
    Iso2302Measurements vision, truth;
    std::vector<double> sorted = o->targets;
    std::sort(sorted.begin(), sorted.end());
    vision.targetsUm = truth.targetsUm = sorted;
    vision.up.assign(sorted.size(), {});
    vision.down = truth.up = truth.down = vision.up;
    std::size_t next = 0;
    std::string missing;
    for (std::size_t k = 0; k < cycle->size() && missing.empty(); ++k) {
      const Iso2302Stop& st = (*cycle)[k];
      while (next < dwells.size() && std::abs(dwells[next].positionUm - st.positionUm) > 1e-6) ++next;
      if (next == dwells.size()) {
        missing = "stop " + std::to_string(k + 1) + " of " + std::to_string(cycle->size()) + " (" +
                  formatExact(st.positionUm) + " µm) was not reached";
        break;
      }
      if (st.direction != 0) {
        const auto i = static_cast<std::size_t>(st.target);
        (st.direction > 0 ? vision.up : vision.down)[i].push_back(dwells[next].visionUm);
        (st.direction > 0 ? truth.up : truth.down)[i].push_back(dwells[next].truthUm);
      }
      ++next;
    }
    nlohmann::json faults = nlohmann::json::array();
    for (Fault f : summary->faults) faults.push_back(toString(f));
    nlohmann::json out{{"ok", false},
                       {"axis", o->axis},
                       {"targets_um", sorted},
                       {"repeats", o->repeats},
                       {"stops", cycle->size()},
                       {"ticks", summary->ticks},
                       {"faults", faults},
                       {"instrument", {{"scale_u_rel", o->scaleURel}, {"device_u_um", o->deviceUUm}}}};
    const Iso2302Instrument inst{o->scaleURel, o->deviceUUm};
    std::string error = missing;
    if (error.empty() && !summary->faults.empty()) error = "the run faulted: " + faults.dump();
    nlohmann::json record = {{"axis", o->axis},
                             {"targets_um", sorted},
                             {"vision", {{"up", vision.up}, {"down", vision.down}}},
                             {"truth", {{"up", truth.up}, {"down", truth.down}}},
                             {"instrument", out["instrument"]}};
    if (error.empty()) {
      auto rv = evaluateIso2302(vision, inst);
      auto rt = evaluateIso2302(truth, {});
      if (!rv.ok()) error = rv.error().message;
      if (rv.ok() && rt.ok()) {
        out["ok"] = true;
        out["vision"] = resultJson(*rv);
        out["truth"] = resultJson(*rt);
        record["result_vision"] = out["vision"];
      }
    }
    if (!error.empty()) out["error"] = error;
    if (writer) {
      nlohmann::json final = params;
      final["iso230_2"] = record;
      writer->setFinalParameters(final);
      writer->appendEvent(static_cast<double>(summary->ticks) / cfg.controlHz, "iso230_result", out.dump());
      Status fs = writer->finish(error.empty() ? RunStatus::Success : RunStatus::Failed, error);
      if (!fs.ok()) {
        out["ok"] = false;
        out["output_error"] = fs.error().message;
        error = fs.error().message;
      }
      out["run_file"] = o->out;
    }
    printJsonLine(out);
    return error.empty() ? 0 : 1;
  };
}

const bool kRegistered =
    registerCommand({"iso230", "ISO 230-2 bidirectional positioning test of one axis (simulated bench)", &setup});

}  // namespace
}  // namespace mtp::cli
