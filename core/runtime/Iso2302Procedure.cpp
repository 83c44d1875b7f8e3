// Iso2302Procedure: the ISO 230-2 test of one axis as one run of the loop (see Iso2302Procedure.h).
#include "mtp/runtime/Iso2302Procedure.h"

#include <algorithm>
#include <cmath>

#include "mtp/analysis/AnalysisErrc.h"
#include "mtp/command/PathGenerators.h"
#include "mtp/command/PathLimits.h"
#include "mtp/io/RunReport.h"
#include "mtp/runtime/RunRecorder.h"

namespace mtp {
namespace {

nlohmann::json quantity(const Iso2302Quantity& q) {
  return {{"value_um", q.value}, {"U_um", q.expandedUm}, {"at_um", q.atUm}, {"to_um", q.toUm}};
}

/// Commanded positions of one stop and of the tick stream are the same sampled numbers; 1 pm
/// absorbs the path's arithmetic.
constexpr double kSamePositionUm = 1e-6;

}  // namespace

nlohmann::json Iso2302Procedure::resultJson(const Iso2302Result& r) {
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

Iso2302Procedure::Iso2302Procedure(Iso2302Plan plan, RunConfig config, std::vector<Iso2302Stop> cycle,
                                   std::size_t minTicks)
    : plan_(std::move(plan)),
      config_(std::move(config)),
      cycle_(std::move(cycle)),
      sortedTargets_(plan_.targetsUm),
      finder_(plan_.axis, minTicks) {
  std::sort(sortedTargets_.begin(), sortedTargets_.end());
}

Result<Iso2302Procedure> Iso2302Procedure::create(const Iso2302Plan& plan, const RunConfig& base) {
  using R = Result<Iso2302Procedure>;
  if (plan.axis != 0 && plan.axis != 1)
    return R::fail(AnalysisErrc::Iso230Input, "axis: the test runs on X (0) or Y (1)");
  if (!(plan.dwellS > 0) || !std::isfinite(plan.dwellS))
    return R::fail(AnalysisErrc::Iso230Input, "dwell: must be > 0 s");
  if (!(plan.speedUmS > 0) || !std::isfinite(plan.speedUmS))
    return R::fail(AnalysisErrc::Iso230Input, "speed: must be > 0 µm/s");
  if (!(plan.instrument.scaleRel >= 0) || !(plan.instrument.deviceUm >= 0) ||
      !std::isfinite(plan.instrument.scaleRel) || !std::isfinite(plan.instrument.deviceUm))
    return R::fail(AnalysisErrc::Iso230Input, "instrument: the uncertainties must be finite and ≥ 0");
  auto cycle = iso2302Cycle(plan.targetsUm, plan.repeats, plan.overrunUm);
  if (!cycle.ok()) return cycle.error();
  // Travel, speed and duration are checked before the plan is sampled (a far target would make
  // millions of points); the sampled path is checked again below (acceleration, point count).
  const PathLimits& lim = base.safety.path;
  const double travel = plan.axis == 0 ? lim.travelXUm : lim.travelYUm;
  const std::string axis = plan.axis == 0 ? "x" : "y";
  double durationS = 2 * plan.dwellS, fromUm = 0;
  for (const Iso2302Stop& st : *cycle) {
    if (std::abs(st.positionUm) > travel)
      return R::fail(AnalysisErrc::Iso230Input, "targets: stop at " + formatExact(st.positionUm) +
                                                    " µm (with the overrun) is beyond the " + axis + " travel of ±" +
                                                    formatExact(travel) + " µm from the start");
    durationS += std::abs(st.positionUm - fromUm) / plan.speedUmS + plan.dwellS;
    fromUm = st.positionUm;
  }
  if (plan.speedUmS > lim.maxSpeedUmS)
    return R::fail(AnalysisErrc::Iso230Input, "speed: " + formatExact(plan.speedUmS) + " µm/s is above the stage's " +
                                                  formatExact(lim.maxSpeedUmS) + " µm/s");
  if (durationS > lim.maxDurationS)
    return R::fail(AnalysisErrc::Iso230Input, "the test cycle would take " + formatExact(durationS) +
                                                  " s, more than the " + formatExact(lim.maxDurationS) +
                                                  " s a run may last");
  std::vector<Pose2> poses{Pose2{0, 0, 0}};
  for (const Iso2302Stop& st : *cycle)
    poses.push_back(plan.axis == 0 ? Pose2{st.positionUm, 0, 0} : Pose2{0, st.positionUm, 0});
  RunConfig cfg = base;
  cfg.path = pointToPointPath(poses, plan.speedUmS, plan.dwellS);
  cfg.path.name = "iso230-" + axis + "-" + std::to_string(plan.targetsUm.size()) + "x" + std::to_string(plan.repeats);
  if (Status st = checkPathLimits(cfg.path, cfg.safety.path); !st.ok())
    return R::fail(AnalysisErrc::Iso230Input, "the test cycle leaves the stage's limits: " + st.error().message);
  cfg.protocol = CommandProtocol::Hybrid;
  const auto minTicks = static_cast<std::size_t>(0.5 * plan.dwellS * cfg.controlHz);
  return Iso2302Procedure(plan, std::move(cfg), std::move(cycle).value(), minTicks);
}

nlohmann::json Iso2302Procedure::parameters(const std::string& source) const {
  return {{"source", source},
          {"axis", plan_.axis == 0 ? "x" : "y"},
          {"targets_um", plan_.targetsUm},
          {"repeats", plan_.repeats},
          {"dwell_s", plan_.dwellS},
          {"speed_um_s", plan_.speedUmS},
          {"overrun_um", plan_.overrunUm},
          {"vision", toString(config_.vision)},
          {"feedback", toString(config_.feedback)},
          {"geometric_errors", config_.geometricErrors ? "on" : "off"},
          {"seed", config_.seed},
          {"instrument", {{"scale_u_rel", plan_.instrument.scaleRel}, {"device_u_um", plan_.instrument.deviceUm}}},
          {"run_config", RunRecorder::configJson(config_)}};
}

void Iso2302Procedure::onTick(const TickSample& t) {
  finder_.onTick(t);
  const double d = plan_.axis == 0 ? t.desired.x : t.desired.y;
  // Consecutive stops differ, and the path goes straight from one to the next: the command equals
  // the next stop's position first when it arrives there.
  if (reached_ < cycle_.size() && std::abs(d - cycle_[reached_].positionUm) <= kSamePositionUm) ++reached_;
}

Iso2302Progress Iso2302Procedure::progress() const {
  Iso2302Progress p;
  p.reached = reached_;
  p.stops = cycle_.size();
  p.targets = static_cast<int>(sortedTargets_.size());
  p.repeats = plan_.repeats;
  const Iso2302Stop& st = cycle_[std::min(reached_, cycle_.size() - 1)];
  p.target = st.target;
  p.repeat = st.repeat;
  p.direction = st.direction;
  return p;
}

Iso2302Outcome Iso2302Procedure::finish(const RunSummary& summary) {
  Iso2302Outcome out;
  const std::vector<Iso2302Dwell>& dwells = finder_.finish();
  out.vision.targetsUm = out.truth.targetsUm = sortedTargets_;
  out.vision.up.assign(sortedTargets_.size(), {});
  out.vision.down = out.truth.up = out.truth.down = out.vision.up;
  std::size_t next = 0;
  std::string missing;
  for (std::size_t k = 0; k < cycle_.size(); ++k) {
    const Iso2302Stop& st = cycle_[k];
    while (next < dwells.size() && std::abs(dwells[next].positionUm - st.positionUm) > kSamePositionUm) ++next;
    if (next == dwells.size()) {
      missing = "stop " + std::to_string(k + 1) + " of " + std::to_string(cycle_.size()) + " (" +
                formatExact(st.positionUm) + " µm) was not reached";
      break;
    }
    if (st.direction != 0) {
      const auto i = static_cast<std::size_t>(st.target);
      (st.direction > 0 ? out.vision.up : out.vision.down)[i].push_back(dwells[next].visionUm);
      (st.direction > 0 ? out.truth.up : out.truth.down)[i].push_back(dwells[next].truthUm);
    }
    ++next;
  }
  nlohmann::json faults = nlohmann::json::array();
  for (Fault f : summary.faults) faults.push_back(toString(f));
  const std::string axis = plan_.axis == 0 ? "x" : "y";
  const nlohmann::json instrument = {{"scale_u_rel", plan_.instrument.scaleRel},
                                     {"device_u_um", plan_.instrument.deviceUm}};
  out.json = {{"ok", false},
              {"axis", axis},
              {"targets_um", sortedTargets_},
              {"repeats", plan_.repeats},
              {"stops", cycle_.size()},
              {"ticks", summary.ticks},
              {"faults", faults},
              {"instrument", instrument}};
  out.record = {{"axis", axis},
                {"targets_um", sortedTargets_},
                {"vision", {{"up", out.vision.up}, {"down", out.vision.down}}},
                {"truth", {{"up", out.truth.up}, {"down", out.truth.down}}},
                {"instrument", instrument}};
  out.error = missing;
  if (!summary.faults.empty())  // the cause first: a fault (the e-stop) ends the cycle early
    out.error = "the run faulted: " + faults.dump() + (missing.empty() ? "" : " (" + missing + ")");
  if (out.error.empty()) {
    auto rv = evaluateIso2302(out.vision, plan_.instrument);
    auto rt = evaluateIso2302(out.truth, {});
    if (!rv.ok()) out.error = rv.error().message;
    if (rv.ok() && !rt.ok()) out.error = "the truth: " + rt.error().message;
    if (rv.ok() && rt.ok()) {
      out.ok = true;
      out.visionResult = *rv;
      out.truthResult = *rt;
      out.json["ok"] = true;
      out.json["vision"] = resultJson(*rv);
      out.json["truth"] = resultJson(*rt);
      out.record["result_vision"] = out.json["vision"];
    }
  }
  if (!out.error.empty()) out.json["error"] = out.error;
  return out;
}

}  // namespace mtp
