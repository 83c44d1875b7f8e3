// `mtp iso230 [--profile P] [--axis x|y] --targets P1,P2,… [--repeats 5] [--dwell-s 1]
//  [--speed-um-s 1000] [--overrun-um 100] [--vision model|render|ideal] [--feedback vision|encoder]
//  [--geometric-errors on|off] [--seed N] [--scale-u-rel U] [--device-u-um U] [--out RUN.mtprun]`:
// the ISO 230-2 bidirectional positioning test of one axis on the simulated bench: the procedure
// of runtime/Iso2302Procedure (the standard's cycle as one point-to-point path after a warm-up
// dwell, the dwells and their deviations: vision x_ref − x̄ and the simulation's truth; the
// workbench runs the same one) through runSimulation (virtual clock).
// Both sets go through analysis/Iso2302 (E↑/E↓/E, M, R↑/R↓/R, B, B̄, A↑/A↓/A with U, k = 2);
// --scale-u-rel and --device-u-um are the measuring instrument's contributions to U (default 0).
// Last stdout line: one JSON object. --out records the run (kind "iso230_2": ticks, frames, the
// deviations and results in the parameters) for `mtp report` (error-versus-position chart).
// Exit status: 0 done, 1 fault or incomplete cycle, 2 usage.
#include "CliSupport.h"
#include "CommandRegistry.h"
#include "mtp/GitHash.h"
#include "mtp/io/RunFileWriter.h"
#include "mtp/io/RunReport.h"
#include "mtp/runtime/Iso2302Procedure.h"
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
    Iso2302Plan plan;
    plan.axis = o->axis == "x" ? 0 : 1;
    plan.targetsUm = o->targets;
    plan.repeats = o->repeats;
    plan.dwellS = o->dwellS;
    plan.speedUmS = o->speedUmS;
    plan.overrunUm = o->overrunUm;
    plan.instrument = {o->scaleURel, o->deviceUUm};
    if (!o->out.empty()) {
      if (!hasExtension(o->out, ".mtprun"))
        throw UsageError("--out must be a run file (.mtprun), got '" + o->out + "'");
      checkOutputFile("--out", o->out, o->overwrite, {{"--profile", o->profile}});
    }
    const Setup s = setupOrDefault(o->profile);
    RunConfig base = applyProfile(s);
    base.vision =
        o->vision == "ideal" ? VisionMode::Ideal : (o->vision == "render" ? VisionMode::Render : VisionMode::Model);
    base.feedback = o->feedback == "vision" ? FeedbackSource::Vision : FeedbackSource::Encoder;
    base.geometricErrors = o->geometric == "on";
    base.seed = o->seed;
    base.pacing = Pacing::VirtualClock;
    auto created = Iso2302Procedure::create(plan, base);
    if (!created.ok()) throw UsageError("--targets/--repeats/--speed-um-s/--overrun-um: " + created.error().message);
    Iso2302Procedure proc = std::move(created).value();
    const RunConfig& cfg = proc.config();
    const nlohmann::json params = proc.parameters("mtp iso230");
    std::unique_ptr<RunFileWriter> writer;
    if (!o->out.empty()) {
      const RunProvenance p = RunRecorder::provenance(s, cfg, "iso230_2", MTP_VERSION, MTP_GIT_HASH, params);
      RunFileWriterOptions wo;
      wo.overwrite = o->overwrite;
      auto w = RunFileWriter::open(o->out, p, wo);
      if (!w.ok()) throw UsageError("--out: " + w.error().message);
      writer = std::move(*w);
    }

    std::int64_t t0 = -1;
    const bool predictorError = cfg.feedback == FeedbackSource::Vision;
    SimulationObservers obs;
    obs.tick = [&](const TickSample& t) {
      if (t0 < 0) t0 = t.tNs;
      proc.onTick(t);
      if (writer) writer->appendTick(RunRecorder::toRecord(t, t0, predictorError));
    };
    obs.frame = [&](const FrameSample& f) {
      if (writer) writer->appendFrame(RunRecorder::toRecord(f, std::max<std::int64_t>(t0, 0)));
    };
    obs.stopAt = [&](std::uint64_t) { return writer && writer->failed(); };
    auto summary = runSimulation(s, cfg, obs);
    if (!summary.ok()) throw UsageError(summary.error().message);

    Iso2302Outcome result = proc.finish(*summary);
    nlohmann::json& out = result.json;
    std::string error = result.error;
    if (writer) {
      nlohmann::json final = params;
      final["iso230_2"] = result.record;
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
