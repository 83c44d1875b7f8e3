// `mtp simulate`: one closed-loop run of chapter 6 on the built-in simulation (virtual clock, or
// paced by the wall clock with --realtime). Last stdout line: the JSON summary.
// --camera SOURCE replaces the synthetic camera by a real one or a recording (hw/CameraSource.h:
// device index, stream URL, video file, frame folder; opened by RunSession through openCamera, as
// in the workbench): render vision (the real estimator) on real-time threads, the stage simulated.
// --out FILE: a run file (.mtprun, any case) or CSV, never over an existing file without
// --overwrite, never over an input of the call, never over a live run's file. A write error (disk
// full) stops the run at the next commit; the run file then reads failed with the error; a CSV is
// written under a temporary name and appears only when complete.
// --stage serial:PATH|udp:HOST:PORT (or the profile's hardware.stage): the stage is a StageLink
// drive (a board, or `mtp stage-emulator`) and the loop runs on its frames (Pacing::Device); the
// vision renders the simulated LCD where the device's encoders put the stage (runtime/StageLinkBench.h);
// with --camera SOURCE too, that camera watches the device's stage instead (its frames on the host
// clock, the device's samples mapped onto it).
// The summary then carries "link": {"frames", "late_replies", "crc_errors", "missed_max", …}.
// --camera-transport gige: the simulated bench is watched by a fake GigE Vision camera in this
// process on 127.0.0.1 and received by AravisCamera over real sockets (GigeCameraLink.h); the
// summary says "camera_transport" and carries "camera_stream" (completed, failed, lost, missing
// packets, …). --camera-fail-at T stops that camera at T (the run then faults vision_loss).
// SIGINT / SIGTERM: the run stops (drive to zero), the run file closes as stopped, the summary is
// printed, exit status 128 + signal; a second signal aborts at once.
// Exit status: 0 done, 1 fault / write error / ticks lost before recording, 2 usage, 128+N signal.
#include <sys/mman.h>

#include <algorithm>
#include <chrono>
#include <iomanip>
#include <iostream>
#include <optional>

#include "CliErrc.h"
#include "CliSupport.h"
#include "CommandRegistry.h"
#include "GigeCameraLink.h"
#include "SignalStop.h"
#include "mtp/GitHash.h"
#include "mtp/command/PathGenerators.h"
#include "mtp/command/PathLoader.h"
#include "mtp/hw/CameraSource.h"
#include "mtp/hw/HwErrc.h"
#include "mtp/io/AtomicOutputFile.h"
#include "mtp/io/IoErrc.h"
#include "mtp/io/ProfileHardware.h"
#include "mtp/runtime/RunConfigProfile.h"
#include "mtp/runtime/RunRecorder.h"
#include "mtp/runtime/RunSession.h"
#include "mtp/runtime/RuntimeErrc.h"
#include "mtp/runtime/Simulation.h"
#include "mtp/runtime/StageLinkBench.h"

namespace mtp::cli {
namespace {

struct Options {
  std::string path = "hysteresis";
  std::string protocol = "hybrid";
  std::string vision = "model";
  double visionHz = 60;
  double latencyMs = 16.7;
  double targetHz = 0;
  std::string feedback = "vision";
  std::string geometric = "off";
  std::string predictor = "on";
  std::uint64_t seed = 1;
  bool realtime = false;
  std::string profile;
  std::string out;
  bool overwrite = false;
  std::string threading = "lifo";
  std::string camera;
  std::string stage;
  std::string target;
  double estopAtS = -1;
  std::string cameraTransport = "direct";
  double cameraFailAtS = -1;
};

nlohmann::json linkJson(const StageLinkDriver& d) {
  const StageLinkCounters c = d.counters();
  nlohmann::json j = {{"device", d.describe()},
                      {"frames", c.frames},
                      {"late_replies", c.lateReplies},
                      {"crc_errors", c.crcErrors},
                      {"missed_max", c.missedMax},
                      {"seq_gaps", c.seqGaps},
                      {"framing_errors", c.framingErrors},
                      {"device_crc_errors", c.deviceCrcErrors},
                      {"replies_sent", c.repliesSent},
                      {"send_errors", c.sendErrors},
                      {"idle_watchdog_trips", c.idleWatchdogTrips},
                      {"reply_max_us", c.replyMaxUs},
                      {"replies_over_period", c.repliesOverPeriod}};
  // Host monotonic ns (steady_clock) of the first frame with a watchdog trip: compare with the
  // emulator's drop_started_ns.
  if (c.watchdogSeenNs != 0) j["watchdog_seen_ns"] = c.watchdogSeenNs;
  if (d.linkLost()) j["link_error"] = d.linkError();
  return j;
}

/// A built-in path (core's builtinPath(), the workbench's too) or a path file, checked against
/// `limits` before it is sampled.
PathPlan resolvePath(const std::string& p, const PathLimits& limits) {
  const auto& names = builtinPathNames();
  if (std::find(names.begin(), names.end(), p) != names.end()) {
    auto plan = builtinPath(p);
    if (!plan.ok()) throw UsageError("--path: " + plan.error().message);
    return std::move(plan).value();
  }
  std::error_code ec;
  if (!std::filesystem::exists(p, ec) && std::filesystem::path(p).extension().empty())
    throw UsageError("--path '" + p + "' is not a built-in path (" + builtinPathList() + ") and no such file exists");
  auto loaded = loadPathFile(p, limits);
  if (!loaded.ok())
    throw UsageError("--path: " + loaded.error().message + " (built-in paths: " + builtinPathList() + ")");
  return std::move(loaded).value();
}

nlohmann::json summaryJson(const RunSummary& s, const RunConfig& cfg) {
  // The run file's summary record (one definition of the figures), plus the run's configuration.
  nlohmann::json j = RunRecorder::summaryRecord(s, cfg.feedback == FeedbackSource::Vision);
  j.update({{"protocol", toString(cfg.protocol)},
            {"vision", toString(cfg.vision)},
            {"feedback", toString(cfg.feedback)},
            {"predictor", cfg.predictor},
            {"geometric_errors", cfg.geometricErrors},
            {"seed", cfg.seed}});
  if (cfg.protocol == CommandProtocol::DigitalCode) {
    j["codes_decoded"] = s.codesDecoded;
    j["parity_errors"] = s.parityErrors;
  }
  if (cfg.pacing == Pacing::RealTime || cfg.pacing == Pacing::Device) {
    j["jitter_median_us"] = s.jitterMedianUs;
    j["jitter_p99_us"] = s.jitterP99Us;
    j["jitter_max_us"] = s.jitterMaxUs;
    j["missed_ticks"] = s.missedTicks;
    j["realtime_priority"] = s.realtimePriority;
    j["memory_locked"] = s.memoryLocked;
  }
  if (s.eStopped) j["estop"] = {{"t_s", s.eStopS}, {"stop_ms", s.eStopStopMs}, {"travel_um", s.eStopTravelUm}};
  return j;
}

Runner setup(CLI::App& sub) {
  auto o = std::make_shared<Options>();
  sub.add_option("--path", o->path,
                 "hysteresis|line|circle|raster|point-to-point|FILE (.csv t_s,x_um,y_um[,theta_rad] or G-code)");
  sub.add_option("--protocol", o->protocol, "hybrid|digital-code")->check(CLI::IsMember({"hybrid", "digital-code"}));
  CLI::Option* visionOption =
      sub.add_option("--vision", o->vision, "ideal|render|model")->check(CLI::IsMember({"ideal", "render", "model"}));
  sub.add_option("--vision-hz", o->visionHz, "vision block rate f_V.B., Hz")
      ->check(positiveNumber("Hz"))
      ->check(CLI::Range(0.1, 100000.0));
  sub.add_option("--latency-ms", o->latencyMs, "exposure → measurement latency, ms")->check(nonNegativeNumber("ms"));
  sub.add_option("--target-hz", o->targetHz, "target update rate f_T.P., Hz (default 0.95·f_V.B., eq. 6.12)")
      ->check(nonNegativeNumber("Hz"))
      ->check(CLI::Range(0.0, 100000.0));
  sub.add_option("--feedback", o->feedback, "vision|encoder")->check(CLI::IsMember({"vision", "encoder"}));
  sub.add_option("--geometric-errors", o->geometric, "on|off")->check(CLI::IsMember({"on", "off"}));
  sub.add_option("--predictor", o->predictor, "on|off")->check(CLI::IsMember({"on", "off"}));
  sub.add_option("--vision-threads", o->threading, "lifo (one thread, latest frame) | fifo (pool, every frame)")
      ->check(CLI::IsMember({"lifo", "fifo"}));
  sub.add_option("--target", o->target, "crosshair|grid: the target shown and estimated (default: the profile's)")
      ->check(CLI::IsMember({"crosshair", "grid"}));
  sub.add_option("--seed", o->seed, "random seed")->check(seedValidator());
  sub.add_flag("--realtime", o->realtime, "pace with the wall clock (real threads)");
  sub.add_option("--estop-at", o->estopAtS,
                 "latch an e-stop at this run time, s, and simulate the stage 5 s more under zero drive (the "
                 "summary's \"estop\" says how long it took to stop and how far it moved)")
      ->check(CLI::Range(0.0, 86400.0));
  sub.add_option("--profile", o->profile, "profile JSON (default: built-in default)");
  sub.add_option("--out", o->out, "time series: RUN.mtprun (run file) or FILE.csv");
  sub.add_flag("--overwrite", o->overwrite, "replace an existing --out file (never an input, never a live run)");
  sub.add_option("--camera", o->camera,
                 "camera for the vision instead of the synthetic one: device index, stream URL, video file or "
                 "frame folder (render vision, implies --realtime; exposure from the profile's "
                 "hardware.camera_exposure_s; the stage stays simulated)");
  sub.add_option("--camera-transport", o->cameraTransport,
                 "direct (the synthetic camera hands its frames to the vision, default) | gige (a fake GigE Vision "
                 "camera in this process renders the simulated bench on 127.0.0.1 and AravisCamera receives it over "
                 "GVCP/GVSP: render vision, implies --realtime)")
      ->check(CLI::IsMember({"direct", "gige"}));
  sub.add_option("--camera-fail-at", o->cameraFailAtS,
                 "with --camera-transport gige: the fake camera stops serving at this run time, s (fault injection: "
                 "the camera gone mid-run)")
      ->check(CLI::Range(0.0, 86400.0));
  sub.add_option("--stage", o->stage,
                 "StageLink stage drive instead of the simulated stage: serial:/dev/ttyACM0 | udp:HOST:PORT (e.g. "
                 "`mtp stage-emulator`); default: the profile's hardware.stage. Runs on the device's clock, render "
                 "vision from its encoder positions");
  return [o, visionOption] {
    SignalStop signals;  // first: every thread started below inherits the blocked signals
    Setup s = setupOrDefault(o->profile);
    if (!o->target.empty()) s.target.pattern = *targetPatternFromName(o->target);
    RunConfig cfg = applyProfile(s);
    cfg.path = resolvePath(o->path, cfg.safety.path);
    cfg.protocol = o->protocol == "hybrid" ? CommandProtocol::Hybrid : CommandProtocol::DigitalCode;
    cfg.vision =
        o->vision == "ideal" ? VisionMode::Ideal : (o->vision == "render" ? VisionMode::Render : VisionMode::Model);
    cfg.visionHz = o->visionHz;
    cfg.latencyS = o->latencyMs * 1e-3;
    cfg.targetHz = o->targetHz;
    cfg.feedback = o->feedback == "vision" ? FeedbackSource::Vision : FeedbackSource::Encoder;
    cfg.geometricErrors = o->geometric == "on";
    cfg.predictor = o->predictor == "on";
    cfg.threading = o->threading == "lifo" ? VisionThreading::SingleLifo : VisionThreading::PoolFifo;
    cfg.seed = o->seed;
    cfg.pacing = o->realtime ? Pacing::RealTime : Pacing::VirtualClock;
    if (!o->camera.empty()) {
      if (visionOption->count() > 0 && o->vision != "render")
        throw UsageError("--camera needs --vision render (the real estimator on its frames), not '" + o->vision + "'");
      cfg.vision = VisionMode::Render;
      cfg.pacing = Pacing::RealTime;  // a camera stamps its frames on the wall clock
      cfg.cameraSource = o->camera;
      cfg.cameraExposureS = s.hardware.cameraExposureS;
    }
    const bool gigeTransport = o->cameraTransport == "gige";
    if (o->cameraFailAtS >= 0 && !gigeTransport) throw UsageError("--camera-fail-at needs --camera-transport gige");
    if (gigeTransport) {
      if (!GigeCameraLink::available())
        throw UsageError("--camera-transport gige: this build has no GenICam support (MTP_WITH_ARAVIS=OFF)");
      if (!o->camera.empty())
        throw UsageError("--camera-transport gige serves the simulated bench's camera; it does not apply to --camera");
      if (visionOption->count() > 0 && o->vision != "render")
        throw UsageError(
            "--camera-transport gige needs --vision render (the real estimator on the received frames), "
            "not '" +
            o->vision + "'");
      cfg.vision = VisionMode::Render;
      cfg.pacing = Pacing::RealTime;  // the camera free-runs on the wall clock
      cfg.cameraSource = "aravis:127.0.0.1";
    }
    const std::string stage = StageLinkBench::stageSpec(s, o->stage);
    if (!stage.empty()) {
      const std::string from = !o->stage.empty() ? "--stage" : "the profile's hardware.stage";
      if (visionOption->count() > 0 && o->vision != "render")
        throw UsageError(from +
                         " needs --vision render (the camera renders where the device's encoders put the "
                         "stage), not '" +
                         o->vision + "'");
      if (gigeTransport)
        throw UsageError(from +
                         " and --camera-transport gige together are not supported: the GigE camera renders the "
                         "simulated bench's stage, not the device's (a real camera: --camera SRC)");
      if (cfg.geometricErrors)
        throw UsageError(from +
                         " with --geometric-errors on: the camera renders from the encoders, which cannot "
                         "see the simulated geometric errors");
      cfg.vision = VisionMode::Render;
      cfg.pacing = Pacing::Device;
      // A hardware camera comes with the StageLink bench (below), not from the run's config.
      cfg.cameraSource.clear();
    }

    // Time series output: a run file through RunRecorder, or a CSV.
    std::unique_ptr<RunRecorder> recorder;
    std::optional<AtomicOutputFile> csvFile;
    const bool runFile = hasExtension(o->out, ".mtprun");
    if (!o->out.empty()) {
      checkOutputFile("--out", o->out, o->overwrite,
                      {{"--profile", o->profile}, {"--path", o->path}, {"--camera", o->camera}});
      if (runFile) {
        const nlohmann::json params = {{"vision", o->vision},
                                       {"vision_hz", o->visionHz},
                                       {"latency_ms", o->latencyMs},
                                       {"feedback", o->feedback},
                                       {"predictor", o->predictor},
                                       {"geometric_errors", o->geometric},
                                       {"seed", o->seed},
                                       {"target_hz", o->targetHz},
                                       {"camera", o->camera},
                                       {"stage", stage},
                                       {"camera_transport", o->cameraTransport}};
        auto r = RunRecorder::open(o->out, s, cfg, MTP_VERSION, MTP_GIT_HASH, params, o->overwrite);
        if (!r.ok()) {
          const std::error_code& code = r.error().code;
          if (code == IoErrc::RunFileExists || code == IoErrc::RunFileRefused || code == IoErrc::RunFileBusy)
            throw UsageError("--out: " + r.error().message);
          throw std::runtime_error(r.error().message);
        }
        recorder = std::move(r).value();
      } else {
        auto f = AtomicOutputFile::create(o->out, o->overwrite);
        if (!f.ok()) throw std::runtime_error(f.error().message);
        csvFile.emplace(std::move(f).value());
        std::ostream& csv = csvFile->stream();
        csv << "t_s,desired_x_um,desired_y_um,ref_x_um,ref_y_um,model_x_um,model_y_um,measured_x_um,measured_y_um,"
               "correction_x_um,correction_y_um,feedback_x_um,feedback_y_um,true_x_um,true_y_um,true_theta_rad,"
               "volt_x,volt_y,encoder_x_um,encoder_y_um,stripe,row\n";
        csv << std::setprecision(9);
      }
    }
    std::int64_t t0 = -1;
    auto onTick = [&](const TickSample& t) {
      if (t0 < 0) t0 = t.tNs;
      if (recorder) recorder->onTick(t);
      if (csvFile)
        csvFile->stream() << static_cast<double>(t.tNs - t0) * 1e-9 << ',' << t.desired.x << ',' << t.desired.y << ','
                          << t.reference.x << ',' << t.reference.y << ',' << t.model.x << ',' << t.model.y << ','
                          << t.measured.x << ',' << t.measured.y << ',' << t.correction.x << ',' << t.correction.y
                          << ',' << t.feedback.x << ',' << t.feedback.y << ',' << t.truth.x << ',' << t.truth.y << ','
                          << t.truth.theta << ',' << t.voltage[0] << ',' << t.voltage[1] << ',' << t.encoder[0] << ','
                          << t.encoder[1] << ',' << t.target.stripeIndex << ',' << t.target.rowIndex << '\n';
    };
    auto onFrame = [&](const FrameSample& f) {
      if (recorder) recorder->onFrame(f);
    };
    // Reasons to end the run early: a signal, or an output that can no longer be written.
    auto outputFailed = [&] { return (recorder && recorder->failed()) || (csvFile && !csvFile->good()); };
    auto mustStop = [&] { return signals.signal() != 0 || outputFailed(); };

    RunSummary summary;
    nlohmann::json link;          // the StageLink counters (--stage)
    nlohmann::json cameraStream;  // the GigE camera's stream statistics (--camera-transport gige)
    std::string cameraDescription;
    std::string visionError;    // the last reason a hardware camera's frame gave no measurement
    std::uint64_t dropped = 0;  // ticks the session could not hand over (full queue)
    if (cfg.pacing == Pacing::VirtualClock) {
      SimulationObservers obs;
      obs.tick = onTick;
      obs.frame = onFrame;
      obs.stopAt = [&](std::uint64_t) { return mustStop(); };
      if (o->estopAtS >= 0) {
        const auto estopTick = static_cast<std::uint64_t>(std::llround(o->estopAtS * cfg.controlHz));
        obs.eStopAt = [estopTick](std::uint64_t k) { return k >= estopTick; };
      }
      auto r = runSimulation(s, cfg, obs);
      if (!r.ok()) throw UsageError(r.error().message);
      summary = *r;
    } else {
      std::unique_ptr<StageLinkBench> stageBench;
      if (!stage.empty()) {
        // Lock the process's memory before the device's session starts (RunSession would lock it
        // at start(): locking a large process stalls its threads for tens of ms, which the device's
        // watchdog would see as missed replies).
        (void)mlockall(MCL_CURRENT | MCL_FUTURE);
        auto b = StageLinkBench::openForRun(stage, s, cfg);
        if (!b.ok()) {
          const std::error_code& code = b.error().code;
          if (code == HwErrc::StageSpec || code == RuntimeErrc::StagePeriod) throw UsageError(b.error().message);
          throw std::runtime_error(b.error().message);
        }
        stageBench = std::move(b).value();
        if (recorder) recorder->onEvent("stage", stageBench->driver().describe());
        if (!o->camera.empty()) {
          // The hardware camera watches the device's stage: its frames on the host clock, the
          // device's samples mapped onto it (runtime/StageLinkBench.h).
          auto cam = openCamera(o->camera, s.hardware.cameraExposureS);
          if (!cam.ok()) throw UsageError(cam.error().message);
          stageBench->attachCamera(std::move(cam).value());
          if (recorder) recorder->onEvent("camera", stageBench->bench().camera->describe());
        }
      }
      // Declared before the session: the receiving camera (owned by the session) goes first, while
      // the fake camera still answers it.
      std::unique_ptr<GigeCameraLink> gige;
      auto session = stageBench      ? RunSession::create(s, cfg, stageBench->bench())
                     : gigeTransport ? RunSession::create(s, cfg, CameraOpening::Later)
                                     : RunSession::create(s, cfg);
      if (!session.ok()) throw UsageError(session.error().message);
      RunSession& rs = **session;
      if (gigeTransport) {
        GigeCameraLink::Options go;
        go.frameRateHz = cfg.visionHz;
        if (s.hardware.cameraExposureS > 0) go.exposureUs = std::clamp(s.hardware.cameraExposureS * 1e6, 10.0, 1e5);
        go.seed = cfg.seed;
        auto g = GigeCameraLink::open(s, *rs.simulatedBench(), go);
        if (!g.ok()) throw std::runtime_error(g.error().message);
        gige = std::move(g).value();
        if (Status a = rs.attachCamera(gige->takeCamera()); !a.ok()) throw std::runtime_error(a.error().message);
        if (recorder) recorder->onEvent("camera", "GigE Vision over loopback: " + gige->source());
      }
      // Nobody watches live frames here; on the device's clock their copies would only cost time.
      if (stageBench) rs.setLiveFrameRateHz(0);
      cameraDescription = rs.cameraDescription();
      if (Status st = rs.start(); !st.ok()) throw std::runtime_error(st.error().message);
      if (recorder && !rs.realtimePriority())
        recorder->onEvent("pacing", "real-time priority (SCHED_FIFO) refused: no privilege; control ticks may be late");
      if (recorder && !rs.memoryLocked())
        recorder->onEvent("pacing", "memory locking (mlockall) refused: no privilege; a page fault may delay a tick");
      std::vector<TickSample> ticks;
      std::vector<FrameSample> frames;
      auto drain = [&] {
        ticks.clear();
        frames.clear();
        rs.ticks().drain(ticks);
        rs.frames().drain(frames);
        for (const auto& t : ticks) onTick(t);
        for (const auto& f : frames) onFrame(f);
        // Every tick lost in the queue is counted, recorded as an event and fails the record.
        const std::uint64_t d = rs.ticks().dropped();
        if (d > dropped && recorder) recorder->onTicksDropped(d - dropped);
        dropped = d;
      };
      const auto started = std::chrono::steady_clock::now();
      bool eStopped = false;
      bool stopSent = false;
      bool cameraFailed = false;
      while (rs.running()) {
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
        drain();
        if (!cfg.cameraSource.empty() || !o->camera.empty()) {
          if (auto live = rs.latestFrame(); live && !live->error.empty()) visionError = live->error;
        }
        const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
        if (gige && o->cameraFailAtS >= 0 && el >= o->cameraFailAtS && !cameraFailed) {
          gige->stopServing();
          cameraFailed = true;
          if (recorder) recorder->onEvent("camera", "the GigE camera stopped serving (--camera-fail-at)");
        }
        if (o->estopAtS >= 0 && !eStopped && el >= o->estopAtS) {
          rs.eStop();
          eStopped = true;
        }
        if (!stopSent && (mustStop() || (eStopped && el >= o->estopAtS + 5.0))) {
          rs.stop();
          stopSent = true;
        }
      }
      rs.wait();
      drain();
      summary = rs.summary();
      // The vision thread's last word (e.g. a camera that stopped answering after the run faulted).
      if (!cfg.cameraSource.empty() || !o->camera.empty()) {
        if (auto live = rs.latestFrame(); live && !live->error.empty()) visionError = live->error;
      }
      if (gige) {
        cameraStream = gige->statistics();
        if (visionError.empty() && cameraStream.contains("last_error"))
          visionError = cameraStream["last_error"].get<std::string>();
        gige->stopRendering();  // the session's bench goes before the fake camera
      }
      if (stageBench) {
        link = linkJson(stageBench->driver());
        if (recorder && stageBench->driver().linkLost())
          recorder->onEvent("stage_link", stageBench->driver().linkError());
      }
    }
    const int signal = signals.signal();
    nlohmann::json result = summaryJson(summary, cfg);
    if (!cfg.cameraSource.empty() || !o->camera.empty()) result["camera"] = cameraDescription;
    result["camera_transport"] = o->cameraTransport;
    if (!cameraStream.is_null()) result["camera_stream"] = cameraStream;
    if (!visionError.empty()) result["vision_error"] = visionError;
    result["ticks_dropped"] = dropped;
    if (!link.is_null()) result["link"] = link;
    if (signal != 0) result["stopped_by"] = SignalStop::name(signal);

    // Close the output; its errors are reported after the summary, which is always printed.
    std::string outputError;
    if (recorder) {
      const std::string stopReason = signal != 0 ? "stopped by " + SignalStop::name(signal) : "";
      if (Status fs = recorder->finish(summary, result, stopReason); !fs.ok()) outputError = fs.error().message;
      if (outputError.empty() && !recorder->selfContained())
        std::cerr << "mtp simulate: note: '" << o->out
                  << "' was held by a reader at the end: its data is complete together with '" << o->out
                  << "-wal' (not folded into the file)\n";
    }
    if (csvFile) {
      if (Status cs = csvFile->commit(); !cs.ok()) outputError = cs.error().message;
    }
    if (dropped > 0 && outputError.empty() && !o->out.empty())
      outputError = "'" + o->out + "' misses " + std::to_string(dropped) +
                    " control ticks (the recorder fell behind: record incomplete)";
    if (!outputError.empty()) result["output_error"] = outputError;
    printJsonLine(result);
    if (!outputError.empty()) {
      std::cerr << "mtp simulate: error: " << outputError << '\n';
      return 1;
    }
    if (signal != 0) return 128 + signal;
    return summary.faults.empty() ? 0 : 1;
  };
}

const bool kRegistered =
    registerCommand({"simulate", "Closed-loop MTP run on the simulated stage (chapter 6)", &setup});

}  // namespace
}  // namespace mtp::cli
