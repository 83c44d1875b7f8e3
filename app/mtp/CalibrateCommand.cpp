// `mtp calibrate magnification|friction|sysid|camera-target|coaxial --simulate [--seed N]
//  [--truth-inv-magnification X] [--truth-breakaway-v V] [--profile P] [--save] [--run-file F [--overwrite]]`:
// runs a calibration procedure of core/calib (the same code the wizards run) on the simulated
// bench whose truth the options set, and prints one JSON object as the last stdout line. --save
// writes the result into the profile P with date, calibration id and the justifying figures; the
// previous calibration stays restorable (`--restore KIND` undoes the active one). --run-file
// records the session (CalibrationRunFile, the wizards' code path): opened before anything moves,
// closed with the result or with the failure / cancellation; --operator, --temperature-c and --notes
// are stored in it ("conditions") for the calibration report's operator and environment fields.
// --stage serial:PATH|udp:HOST:PORT (or, without --simulate, the profile's hardware.stage): the
// stage is a StageLink drive (a board or `mtp stage-emulator`) paced by its own frames, the camera
// the synthetic one rendering the simulated LCD where the device's encoders put the stage
// (calib/StageLinkRig); --truth-inv-magnification / --truth-axis-offset-px set that camera's
// optics, the physics (friction, motor) are the device's. The output then carries "stage" and
// "link" (the link counters) instead of the plant's truth.
#include <sys/mman.h>

#include <cmath>
#include <iostream>
#include <optional>

#include "CliSupport.h"
#include "CommandRegistry.h"
#include "mtp/GitHash.h"
#include "mtp/calib/CalibrationFactory.h"
#include "mtp/calib/CalibrationProfile.h"
#include "mtp/calib/CalibrationRunFile.h"
#include "mtp/calib/CalibrationRunner.h"
#include "mtp/calib/SimulatedRig.h"
#include "mtp/calib/StageLinkRig.h"
#include "mtp/hw/HwErrc.h"
#include "mtp/io/ProfileFile.h"

namespace mtp::cli {
namespace {

struct Args {
  std::string kind;
  bool simulate = false;
  std::uint64_t seed = 1;
  double truthInvM = 0;
  double truthBreakawayV = 0;
  std::vector<double> truthAxisOffsetPx;
  std::string friction;
  int frames = 0;
  int repeats = 0;
  int angles = 0;
  std::string axis = "x";
  std::string profile;
  std::string stage;
  bool save = false;
  std::string runFile;
  bool overwrite = false;
  std::string restore;
  bool progress = false;
  CalibrationConditions conditions;
};

std::string canonicalKind(std::string k) {
  for (auto& c : k)
    if (c == '-') c = '_';
  return k;
}

int restoreCalibration(const Args& a) {
  if (a.profile.empty()) throw UsageError("--restore needs --profile P (the profile to change)");
  LoadedProfile p = loadProfile(a.profile);
  nlohmann::json doc = toJson(p.setup);
  auto r = restorePreviousCalibration(doc, canonicalKind(a.restore));
  if (!r) {
    printJsonLine({{"ok", false}, {"error", r.error().name()}, {"message", r.error().message}});
    return 1;
  }
  saveProfile(a.profile, doc);
  const auto active = activeCalibrations(doc);
  const auto it = active.find(r->kind);
  printJsonLine({{"ok", true},
                 {"restored_kind", r->kind},
                 {"withdrawn_id", r->id},
                 {"active_id", it == active.end() ? nlohmann::json(nullptr) : nlohmann::json(it->second)},
                 {"profile", a.profile}});
  return 0;
}

int run(const Args& a) {
  if (!a.restore.empty()) return restoreCalibration(a);
  const std::string kind = canonicalKind(a.kind);
  if (kind.empty()) throw UsageError("name the calibration: magnification, friction, sysid, camera-target or coaxial");
  const auto kinds = calibrationKinds();
  if (std::find(kinds.begin(), kinds.end(), kind) == kinds.end())
    throw UsageError("unknown calibration '" + a.kind + "' (magnification, friction, sysid, camera-target, coaxial)");
  if (a.save && a.profile.empty()) throw UsageError("--save needs --profile P (the profile file to write)");
  if (a.truthInvM != 0 && !(a.truthInvM > 0 && std::isfinite(a.truthInvM)))
    throw UsageError("--truth-inv-magnification must be > 0");
  if (a.truthBreakawayV != 0 && !(a.truthBreakawayV > 0 && a.truthBreakawayV < 12))
    throw UsageError("--truth-breakaway-v must be in (0, 12) V");
  if (!a.friction.empty() && a.friction != "on" && a.friction != "off")
    throw UsageError("--friction must be 'on' or 'off', got '" + a.friction + "'");
  if (a.axis != "x" && a.axis != "y") throw UsageError("--axis must be x or y");
  if (!a.truthAxisOffsetPx.empty() && a.truthAxisOffsetPx.size() != 2)
    throw UsageError("--truth-axis-offset-px takes two numbers: U V");

  if (!a.runFile.empty()) checkOutputFile("--run-file", a.runFile, a.overwrite, {{"--profile", a.profile}});
  const LoadedProfile profile = a.profile.empty() ? defaultProfile() : loadProfile(a.profile);
  // --simulate keeps the simulated stage unless --stage names a drive; without it the profile's.
  const std::string stage = a.simulate ? a.stage : StageLinkBench::stageSpec(profile.setup, a.stage);
  if (!a.simulate && stage.empty())
    throw UsageError(
        "give --simulate (the built-in simulation) or a StageLink stage (--stage SPEC, or a profile with "
        "hardware.stage)");
  const std::string from = !a.stage.empty() ? "--stage" : "the profile's hardware.stage";
  if (!stage.empty() && (a.truthBreakawayV != 0 || !a.friction.empty()))
    throw UsageError(from +
                     ": the stage's physics are the device's (--truth-breakaway-v and --friction are "
                     "for the simulated stage)");
  SimulationTruth truth;
  truth.seed = a.seed;
  truth.invMagnification = a.truthInvM;
  if (a.truthBreakawayV > 0) truth.breakawayV = a.truthBreakawayV;
  // Friction: on for the friction calibration; off for identification unless asked (as `mtp sysid`).
  truth.friction = a.friction.empty() ? kind != "sysid" : a.friction == "on";
  if (stage.empty() && kind == "friction" && !truth.friction)
    throw UsageError("the friction calibration needs --friction on");
  if (a.truthAxisOffsetPx.size() == 2) truth.rotationAxisOffsetPx = {a.truthAxisOffsetPx[0], a.truthAxisOffsetPx[1]};
  std::optional<SimulatedRig> sim;
  std::unique_ptr<StageLinkRig> device;
  if (stage.empty()) {
    sim.emplace(profile.setup, truth);
  } else {
    // Memory locked before the device's session starts (a later lock stalls the process for tens
    // of ms, which the device's watchdog would see); refused without the privilege.
    (void)mlockall(MCL_CURRENT | MCL_FUTURE);
    auto d = StageLinkDriver::open(stage);
    if (!d.ok()) {
      if (d.error().code == HwErrc::StageSpec) throw UsageError(from + ": " + d.error().message);
      printJsonLine({{"ok", false}, {"kind", kind}, {"error", d.error().name()}, {"message", d.error().message}});
      return 1;
    }
    device =
        std::make_unique<StageLinkRig>(std::shared_ptr<StageLinkDriver>(std::move(d).value()), profile.setup, truth);
  }
  CalibrationRig& rig = sim ? sim->rig() : device->rig();
  const bool simulated = stage.empty();
  const std::string source = simulated ? "mtp calibrate --simulate" : "mtp calibrate --stage";
  auto linkJson = [&device]() -> nlohmann::json {
    if (!device) return nullptr;
    const StageLinkDriver& d = device->driver();
    const StageLinkCounters c = d.counters();
    nlohmann::json j = {{"frames", c.frames},
                        {"late_replies", c.lateReplies},
                        {"crc_errors", c.crcErrors},
                        {"missed_max", c.missedMax},
                        {"seq_gaps", c.seqGaps},
                        {"replies_sent", c.repliesSent},
                        {"idle_watchdog_trips", c.idleWatchdogTrips}};
    if (d.linkLost()) j["link_error"] = d.linkError();
    return j;
  };

  CalibrationSettings settings;
  settings.frames = a.frames;
  settings.repeats = a.repeats;
  settings.angles = a.angles;
  settings.axis = a.axis == "x" ? 0 : 1;
  auto procedure = makeCalibration(kind, rig, settings);
  std::optional<CalibrationRunFile> runFile;
  if (!a.runFile.empty()) {
    CalibrationRunInfo info{
        kind, simulated, source, MTP_VERSION, MTP_GIT_HASH, calibrationSettingsJson(settings), a.conditions};
    info.settings["seed"] = a.seed;
    auto f = CalibrationRunFile::open(a.runFile, info, profile.setup, a.overwrite);
    if (!f) {
      printJsonLine({{"ok", false}, {"kind", kind}, {"error", f.error().name()}, {"message", f.error().message}});
      return 1;
    }
    runFile.emplace(std::move(*f));
  }
  RunnerOptions ro;
  ro.progressEvery = 200;
  ro.onProgress = [&](const RunnerProgress& p) {
    if (runFile) runFile->phase(p.phase);
    if (a.progress)
      std::cerr << "\r" << static_cast<int>(p.fraction * 100) << " % " << p.phase << "        " << std::flush;
  };
  auto report = runCalibration(*procedure, std::stop_token{}, ro);
  rig.stop();
  if (a.progress) std::cerr << "\n";
  if (runFile) {
    if (auto s = runFile->record(report); !s) {
      printJsonLine({{"ok", false}, {"kind", kind}, {"error", s.error().name()}, {"message", s.error().message}});
      return 1;
    }
  }
  if (!report) {
    nlohmann::json fail{
        {"ok", false}, {"kind", kind}, {"error", report.error().name()}, {"message", report.error().message}};
    if (!a.runFile.empty()) fail["run_file"] = a.runFile;
    if (device) {
      fail["stage"] = device->driver().describe();
      fail["link"] = linkJson();
    }
    printJsonLine(fail);
    return 1;
  }
  nlohmann::json out = report->result;
  out["ok"] = true;
  out["kind"] = kind;
  out["simulated"] = simulated;
  out["seed"] = a.seed;
  if (sim) {
    out["truth"] = {{"inv_magnification", sim->trueInvMagnification()},
                    {"lcd_pitch_v_um", sim->truePitchVUm()},
                    {"friction", truth.friction},
                    {"breakaway_v", truth.breakawayV},
                    {"rotation_axis_offset_px", {truth.rotationAxisOffsetPx.x(), truth.rotationAxisOffsetPx.y()}},
                    {"arx",
                     {{"a1", sim->stageParams().x.model.arx.a1},
                      {"a2", sim->stageParams().x.model.arx.a2},
                      {"b0", sim->stageParams().x.model.arx.b0}}}};
  } else {
    // The camera's optics are simulated here; the stage is the device's.
    SimulatedBench& optics = device->bench().simulation();
    out["truth"] = {{"inv_magnification", optics.trueInvMagnification()},
                    {"lcd_pitch_v_um", optics.truePitchVUm()},
                    {"rotation_axis_offset_px", {truth.rotationAxisOffsetPx.x(), truth.rotationAxisOffsetPx.y()}}};
    out["stage"] = device->driver().describe();
    out["link"] = linkJson();
  }
  out["summary"] = report->summary;
  if (profile.migration.migrated()) out["profile_migrated_from"] = profile.migration.fromVersion;
  if (!a.runFile.empty()) out["run_file"] = a.runFile;
  if (a.save) {
    nlohmann::json doc = toJson(profile.setup);
    auto rec = acceptCalibration(doc, *report, source, simulated);
    if (!rec) {
      printJsonLine({{"ok", false}, {"kind", kind}, {"error", rec.error().name()}, {"message", rec.error().message}});
      return 1;
    }
    saveProfile(a.profile, doc);
    out["calibration_id"] = rec->id;
    out["replaces"] = rec->replaces.empty() ? nlohmann::json(nullptr) : nlohmann::json(rec->replaces);
    out["profile"] = a.profile;
  }
  printJsonLine(out);
  return 0;
}

Runner setup(CLI::App& sub) {
  auto a = std::make_shared<Args>();
  sub.add_option("KIND", a->kind, "magnification | friction | sysid | camera-target | coaxial");
  sub.add_flag("--simulate", a->simulate,
               "run on the built-in simulation (the stage too, unless --stage names a StageLink drive)");
  sub.add_option("--stage", a->stage,
                 "StageLink stage drive: serial:/dev/ttyACM0 | udp:HOST:PORT (e.g. `mtp stage-emulator`); "
                 "default without --simulate: the profile's hardware.stage. Paced by the device, the synthetic "
                 "camera rendering from its encoder positions");
  sub.add_option("--seed", a->seed, "seed of the simulated frames / initial state (default 1)")->check(seedValidator());
  sub.add_option("--truth-inv-magnification", a->truthInvM, "simulated true M⁻¹ (default: the profile's)");
  sub.add_option("--truth-breakaway-v", a->truthBreakawayV, "simulated static friction of X and Y, V (default 1.25)");
  sub.add_option("--truth-axis-offset-px", a->truthAxisOffsetPx, "coaxial: simulated rotation axis offset U V, px")
      ->expected(2);
  sub.add_option("--friction", a->friction, "simulated friction on|off (default: on, off for sysid)");
  sub.add_option("--frames", a->frames, "magnification: frames for eq. 4.36 (default 50)")->check(integerAtLeast(1));
  sub.add_option("--repeats", a->repeats, "friction: ramps per axis and direction (default 5)")
      ->check(integerAtLeast(1));
  sub.add_option("--angles", a->angles, "coaxial: camera angles over the turn (default 8)")->check(integerAtLeast(3));
  sub.add_option("--axis", a->axis, "sysid: axis x|y (default x)");
  sub.add_option("--profile", a->profile, "profile JSON to start from (and to write with --save)");
  sub.add_flag("--save", a->save, "write the result into --profile (date, id, figures; previous kept restorable)");
  sub.add_option("--restore", a->restore, "undo the active calibration of KIND in --profile (no measurement)");
  sub.add_option("--run-file", a->runFile, "also record the session into this run file (.mtprun)");
  sub.add_flag("--overwrite", a->overwrite, "replace an existing --run-file (never a live run's)");
  sub.add_flag("--progress", a->progress, "progress on stderr");
  sub.add_option("--operator", a->conditions.operatorName, "operator's name, stored with --run-file");
  sub.add_option("--temperature-c", a->conditions.temperatureC, "ambient temperature, °C, stored with --run-file")
      ->check(CLI::Range(-50.0, 100.0));
  sub.add_option("--notes", a->conditions.notes, "notes on the environment, stored with --run-file");
  return [a] { return run(*a); };
}

const bool kRegistered = registerCommand(
    {"calibrate", "Calibrate magnification, friction threshold, ARX model, camera/target or coaxiality", &setup});

}  // namespace
}  // namespace mtp::cli
