#include "mtp/runtime/LoopCore.h"

#include <algorithm>
#include <cmath>
#include <deque>

#include "mtp/command/CommandSplitter.h"
#include "mtp/control/LeadLag.h"
#include "mtp/control/Pid.h"
#include "mtp/control/SmithPredictor.h"
#include "mtp/hw/Camera.h"
#include "mtp/hw/SimulatedStageDriver.h"
#include "mtp/hw/TargetSink.h"
#include "mtp/io/JsonFields.h"
#include "mtp/target/OffsetCode.h"

namespace mtp {
namespace {

constexpr double kNsPerS = 1e9;

// Stage geometric errors used with --geometric-errors on unless the profile gives
// "stage": {"geometric_errors": {...}}: larger than StageGeometricErrors::typical() so that an
// encoder loop visibly shows them (≈ 15 µm over the 3 mm hysteresis path). The periodic pitch
// error is kept small: at 2 mm/s a 250 µm period is 8 Hz, faster than a 60 Hz vision loop corrects.
StageGeometricErrors demoGeometricErrors() {
  StageGeometricErrors e;
  e.pitchAmplitudeXUm = 0.8;
  e.pitchAmplitudeYUm = 0.6;
  e.cumulativeXPpm = 4000;  // 12 µm over 3 mm
  e.cumulativeYPpm = 3000;  // 4.5 µm over 1.5 mm
  e.squarenessRad = 3e-3;   // 4.5 µm over 1.5 mm
  e.thermalDriftXUm = 3.0;
  e.thermalDriftYUm = 2.0;
  e.thermalTimeConstantS = 30;
  return e;
}

StageGeometricErrors profileGeometricErrors(const Setup& setup) {
  StageGeometricErrors e = demoGeometricErrors();
  const JsonFields root(setup.document, "");
  const JsonFields stage = root.object("stage", true);
  if (!stage.has("geometric_errors")) return e;
  const JsonFields g = stage.object("geometric_errors");
  e.pitchAmplitudeXUm = g.number("pitch_amplitude_x_um", e.pitchAmplitudeXUm);
  e.pitchAmplitudeYUm = g.number("pitch_amplitude_y_um", e.pitchAmplitudeYUm);
  e.pitchPeriodUm = g.positive("pitch_period_um", e.pitchPeriodUm);
  e.cumulativeXPpm = g.number("cumulative_x_ppm", e.cumulativeXPpm);
  e.cumulativeYPpm = g.number("cumulative_y_ppm", e.cumulativeYPpm);
  e.squarenessRad = g.number("squareness_rad", e.squarenessRad);
  e.thermalDriftXUm = g.number("thermal_drift_x_um", e.thermalDriftXUm);
  e.thermalDriftYUm = g.number("thermal_drift_y_um", e.thermalDriftYUm);
  e.thermalTimeConstantS = g.positive("thermal_time_constant_s", e.thermalTimeConstantS);
  return e;
}

PidParams pidFrom(const AxisGains& g, double sat, double dt) {
  PidParams p;
  p.kp = g.kp;
  p.ki = g.tiS > 0 ? g.kp / g.tiS : 0.0;
  p.kd = g.kp * g.tdS;
  p.derivativeFilterTauS = g.derivFilterS;
  p.outputLimitV = sat;
  p.integratorLimitV = sat;
  p.resetThreshold = g.integralResetUm;
  p.dtS = dt;
  return p;
}

struct AxisLoop {
  SmithPredictor predictor;
  Pid pid;
  LeadLag leadLag;
  bool useLeadLag = false;
  double held = 0;  // no-predictor: latest measured axis position (zero-order hold)
};

struct Pending {
  FrameSample frame;
  Eigen::Vector2d shiftAtExposure;
};

}  // namespace

struct LoopCore::Impl {
  Setup setup;
  RunConfig cfg;
  bool inlineVision = true;
  double dt = 0.001;
  std::int64_t periodNs = 1'000'000;
  std::int64_t startNs = 0;
  std::uint64_t tickIndex = 0;
  PathPlan path;
  double pathT = 0;  // path progress τ, s
  bool pathEndReached = false;
  double endReachedS = 0;
  double kvUmPerSPerV = 1;  // steady-state axis speed per volt
  double kvRadPerSPerV = 1;

  CommandSplitter splitter{LcdGeometry{}};
  std::unique_ptr<SimulatedStageDriver> stage;
  AxisLoop ax[3];
  TargetPlacement startPlacement;
  TargetState shown;
  CommandSplit shownSplit;             // H_m of the command the shown target was made for
  Eigen::Vector2d targetUm{0, 0};      // shown target displacement (LCD µm)
  Eigen::Vector2d offsetUm{0, 0};      // shown code offset (digital code)
  Eigen::Vector2d cumShift{0, 0};      // Σ jumps of (target − offset)
  Eigen::Vector2d digitalCmd{0, 0};    // digital code: command carried by the shown target (stage µm)
  Eigen::Vector2d digitalVel{0, 0};    // digital code: average command velocity of the last slot
  std::int64_t digitalVelUntilNs = 0;  // … fed forward during that slot
  std::int64_t nextSlotNs = 0;
  double slotPeriodS = 0;
  std::int64_t nextExposureNs = 0;
  std::uint64_t frameIndex = 0;
  std::deque<Pending> pending;    // inline vision: frames waiting for their ready time
  std::deque<FrameJob> jobShift;  // threaded: shift at exposure by job index (not needed inline)
  std::unique_ptr<VisionWorker> worker;
  std::unique_ptr<Camera> threadCamera;  // for the vision thread's worker (makeWorker)
  SpscQueue<FrameJob> jobQ{256};
  SpscQueue<FrameSample> resQ{256};
  std::int64_t lastValidNs = 0;
  FrameSample lastFrame;
  Eigen::Vector2d jog{0, 0};
  double jogTheta = 0;

  RunState state = RunState::Running;
  bool eStopLatched = false;
  bool stopRequested = false;
  std::vector<Fault> faults;
  bool finished = false;
  bool pendingParams = false;
  ControllerParams newParams;

  TickSample last;
  std::function<void(const TickSample&)> tickObs;
  std::function<void(const FrameSample&)> frameObs;
  TargetSink* sink = nullptr;

  // Statistics.
  double maxDev = 0, sumDev2 = 0;
  std::uint64_t devN = 0;
  double sumPe2 = 0;
  std::uint64_t peN = 0;
  std::uint64_t targetChanges = 0, framesDelivered = 0, framesCaptured = 0, codes = 0, parityErrors = 0;
  int velocityStops = 0;
  bool moving = false;
  Pose2 prevTruth;
  double speedFilt = 0;
  double meanPathSpeed = 0;
  double completionS = 0;
  double maxDurationS = 0;

  double timeS() const { return static_cast<double>(tickIndex) * dt; }
  std::int64_t now() const { return startNs + static_cast<std::int64_t>(tickIndex) * periodNs; }

  void fault(Fault f) {
    if (std::find(faults.begin(), faults.end(), f) == faults.end()) faults.push_back(f);
    state = RunState::Faulted;
    stage->stop();
  }

  // Command (stage axes) at path time τ plus jog.
  Eigen::Vector2d commandAt(double tau) const {
    const PathPoint p = path.sample(tau);
    return Eigen::Vector2d(p.xUm, p.yUm) + jog;
  }

  void showTarget(const CommandSplit& split, const Eigen::Vector2d& offset, std::int64_t t) {
    const Eigen::Vector2d newTarget = split.targetUm;
    TargetPlacement pl = startPlacement;
    pl.stripeIndex += split.stripeSteps;
    pl.rowIndex += split.rowSteps;
    pl.codeOffsetXUm = offset.x();
    pl.codeOffsetYUm = offset.y();
    const Eigen::Vector2d jump = (newTarget - offset) - (targetUm - offsetUm);
    const bool changed = !(pl == shown.placement);
    shownSplit = split;
    if (!changed) return;
    shown.placement = pl;
    shown.sequence++;
    shown.shownNs = sink ? sink->show(shown) : t;
    if (cfg.protocol == CommandProtocol::DigitalCode) {
      const LcdGeometry& lcd = setup.lcd;
      OffsetCodeLayout lay = setup.target.offsetCode;
      auto w = encodeOffset(offset.x(), offset.y(), lcd, lay);
      shown.codeX = w.ok() ? w->xCode : -1;
      shown.codeY = w.ok() ? w->yCode : -1;
    }
    targetUm = newTarget;
    offsetUm = offset;
    cumShift += jump;
    ++targetChanges;
    // Eq. 6.11: the model of x̄ is re-initialised with the target: x̂ = (x_target − x_offset) − x̂_pos.
    // The predictor integrates the axis position x̂_pos (the same coordinates as the plant, whose ARX
    // model is not exactly translation invariant: 1 + a1 + a2 ≠ 0), so the re-initialisation is the
    // shift of the target term, applied from this tick on; the stage and the model's velocity are
    // continuous.
  }

  void hostSlot(std::int64_t t) {
    const double T = path.durationS();
    if (cfg.protocol == CommandProtocol::Hybrid) {
      // Look ahead by up to half a slot, but never more than one step of the LCD per axis so that
      // the current command stays within reach of the new target.
      const Eigen::Vector2d c0 = splitter.toLcd(commandAt(pathT));
      double l = std::min(0.5 * slotPeriodS, T - pathT);
      for (int i = 0; i < 30 && l > 1e-6; ++i) {
        const Eigen::Vector2d d = splitter.toLcd(commandAt(pathT + l)) - c0;
        if (std::abs(d.x()) <= splitter.stepXUm() && std::abs(d.y()) <= splitter.stepYUm()) break;
        l *= 0.5;
      }
      showTarget(splitter.split(commandAt(std::max(0.0, pathT + std::max(l, 0.0)))), {0, 0}, t);
    } else {
      // Digital code: the command advances by one slot of path time, at most one LCD step per axis,
      // and waits while the loop is still far from the previous command (Fig 6.12 wait time).
      const double e =
          std::hypot(digitalCmd.x() - ax[0].predictor.feedback(), digitalCmd.y() - ax[1].predictor.feedback());
      const bool waiting = cfg.feedback == FeedbackSource::Vision && e > 0.5 * splitter.stepXUm();
      double next = pathT;
      if (!waiting && state == RunState::Running) {
        const Eigen::Vector2d c0 = splitter.toLcd(commandAt(pathT));
        double l = std::min(slotPeriodS, T - pathT);
        for (int i = 0; i < 30 && l > 1e-6; ++i) {
          const Eigen::Vector2d d = splitter.toLcd(commandAt(pathT + l)) - c0;
          if (std::abs(d.x()) <= splitter.stepXUm() && std::abs(d.y()) <= splitter.stepYUm()) break;
          l *= 0.5;
        }
        next = std::min(T, pathT + std::max(l, 0.0));
      }
      const Eigen::Vector2d cmd = commandAt(next);
      digitalVel = (cmd - digitalCmd) / slotPeriodS;
      digitalVelUntilNs = t + static_cast<std::int64_t>(std::llround(slotPeriodS * kNsPerS));
      digitalCmd = cmd;
      pathT = next;
      const CommandSplit s = splitter.split(cmd);
      // Quantise the offset to the code step (what the code can carry), offset = −fine ∈ [0, step).
      const double q = setup.target.offsetCode.stepUm;
      Eigen::Vector2d off(std::round(-s.fineUm.x() / q) * q, std::round(-s.fineUm.y() / q) * q);
      const int maxX = maxOffsetCodeX(setup.lcd, setup.target.offsetCode);
      const int maxY = maxOffsetCodeY(setup.lcd, setup.target.offsetCode);
      CommandSplit adj = s;
      if (off.x() > maxX * q) {
        off.x() = 0;
        adj.stripeSteps -= 1;
        adj.targetUm.x() -= splitter.stepXUm();
      }
      if (off.y() > maxY * q) {
        off.y() = 0;
        adj.rowSteps -= 1;
        adj.targetUm.y() -= splitter.stepYUm();
      }
      adj.fineUm = adj.commandLcdUm - adj.targetUm;
      showTarget(adj, off, t);
    }
  }

  void dispatchFrame(std::int64_t t, const Pose2& truth) {
    FrameJob job;
    job.exposureMidNs = t;
    job.index = frameIndex++;
    job.runTimeS = timeS();
    job.truth = truth;
    job.shown = shown;
    job.targetLcdUm = targetUm;
    job.offsetUm = offsetUm;
    job.shiftAtExposure = cumShift;
    ++framesCaptured;
    // Ideal vision (Fig 6.15): the measurement at the control rate with no delay.
    const double latS = cfg.vision == VisionMode::Ideal ? 0.0 : cfg.latencyS;
    const std::int64_t latNs = static_cast<std::int64_t>(std::llround(latS * kNsPerS));
    if (inlineVision) {
      FrameSample f = worker->process(job);
      f.readyNs = t + latNs;
      pending.push_back({f, cumShift});
    } else {
      jobShift.push_back(job);
      jobQ.tryPush(job);
    }
  }

  void applyFrame(const FrameSample& f, const Eigen::Vector2d& shiftAtExp, std::int64_t t) {
    ++framesDelivered;
    if (f.codeX >= 0) ++codes;
    if (f.parityError) ++parityErrors;
    lastFrame = f;
    lastFrame.readyNs = t;
    if (frameObs) frameObs(lastFrame);
    if (!f.valid) return;
    lastValidNs = t;
    const double meas[3] = {f.measured.x, f.measured.y, f.measured.theta};
    for (int a = 0; a < 3; ++a) {
      // X/Y: the measured axis position x = (x_target − x_offset) − x̄ at the exposure (eq. 6.1, 6.3).
      const double pos = a < 2 ? shiftAtExp[a] - meas[a] : meas[a];
      (void)ax[a].predictor.applyMeasurement(pos, f.exposureMidNs);
      ax[a].held = pos;
    }
  }

  void deliverFrames(std::int64_t t) {
    if (inlineVision) {
      while (!pending.empty() && pending.front().frame.readyNs <= t) {
        applyFrame(pending.front().frame, pending.front().shiftAtExposure, t);
        pending.pop_front();
      }
      return;
    }
    FrameSample f;
    while (resQ.tryPop(f)) {
      // Shift at the latest job exposed at or before the frame (a hardware camera stamps its own
      // exposure time, later than the job's request).
      Eigen::Vector2d shift = cumShift;
      while (!jobShift.empty() && jobShift.front().exposureMidNs < f.exposureMidNs) {
        shift = jobShift.front().shiftAtExposure;
        jobShift.pop_front();
      }
      if (!jobShift.empty() && jobShift.front().exposureMidNs == f.exposureMidNs) {
        shift = jobShift.front().shiftAtExposure;
        jobShift.pop_front();
      }
      applyFrame(f, shift, t);
    }
  }

  void step();
};

void LoopCore::Impl::step() {
  const std::int64_t t = now();
  const Pose2 truth = stage->truePose();
  const StageReadout enc = stage->read();

  // 1. Vision (exposure before the host update: the frame sees the target shown up to now).
  const bool ideal = cfg.vision == VisionMode::Ideal;
  if (ideal || t >= nextExposureNs) {
    dispatchFrame(t, truth);
    const double fvb = ideal ? 1.0 / dt : cfg.visionHz;
    double next = 1.0 / fvb;
    if (!ideal && cfg.threading == VisionThreading::SingleLifo) next = std::max(next, cfg.latencyS);
    nextExposureNs = t + static_cast<std::int64_t>(std::llround(next * kNsPerS));
  }
  deliverFrames(t);

  // 2. Host at f_T.P.
  const bool active = state == RunState::Running;
  if (active && t >= nextSlotNs) {
    hostSlot(t);
    nextSlotNs += static_cast<std::int64_t>(std::llround(slotPeriodS * kNsPerS));
  }

  // 3. Control. Path progress (hybrid: continuous while the shown target can carry the command).
  const double T = path.durationS();
  double pathVel[2] = {0, 0};
  Eigen::Vector2d cmdStage;
  if (cfg.protocol == CommandProtocol::Hybrid) {
    if (active && pathT < T) {
      const double tryT = std::min(T, pathT + dt);
      const Eigen::Vector2d fine = splitter.toLcd(commandAt(tryT)) - targetUm;
      if (std::abs(fine.x()) <= 2 * splitter.stepXUm() && std::abs(fine.y()) <= 2 * splitter.stepYUm()) {
        const Eigen::Vector2d v = (commandAt(tryT) - commandAt(pathT)) / dt;
        pathVel[0] = v.x();
        pathVel[1] = v.y();
        pathT = tryT;
      }
    }
    cmdStage = commandAt(pathT);
  } else {
    cmdStage = digitalCmd + jog - Eigen::Vector2d(0, 0);
    if (active && pathT < T) {
      pathVel[0] = digitalVel.x();
      pathVel[1] = digitalVel.y();
    }
  }
  if (!pathEndReached && pathT >= T) {
    pathEndReached = true;
    endReachedS = timeS();
  }
  const double thetaCmd = path.sample(pathT).thetaRad + jogTheta;
  const Eigen::Vector2d cmdLcd = splitter.toLcd(cmdStage);
  const Eigen::Vector2d ref =
      cfg.protocol == CommandProtocol::Hybrid ? Eigen::Vector2d(targetUm - cmdLcd) : Eigen::Vector2d(0, 0);

  std::array<double, 3> volts{0, 0, 0};
  double fb[3], err[3];
  for (int a = 0; a < 3; ++a) {
    AxisLoop& L = ax[a];
    if (cfg.feedback == FeedbackSource::Encoder) {
      fb[a] = enc.encoder[a];
      err[a] = a < 2 ? cmdLcd[a] - fb[a] : thetaCmd - fb[a];
    } else {
      // ŝ of x̄ = (x_target − x_offset) − (x̂_pos + d̄); error = ŝ − x_ref (= command − position).
      const double pos = cfg.predictor ? L.predictor.feedback() : L.held;
      fb[a] = a < 2 ? cumShift[a] - pos : pos;
      err[a] = a < 2 ? fb[a] - ref[a] : thetaCmd - fb[a];
    }
  }
  // Safety checks.
  if (state == RunState::Running) {
    const double fe = cfg.safety.followingErrorUm;
    if (fe > 0 && (std::abs(err[0]) > fe || std::abs(err[1]) > fe)) fault(Fault::FollowingError);
    if (std::abs(enc.encoder[0]) > cfg.safety.path.travelXUm || std::abs(enc.encoder[1]) > cfg.safety.path.travelYUm)
      fault(Fault::TravelLimit);
    if (enc.fault) fault(Fault::Hardware);
    if (cfg.feedback == FeedbackSource::Vision && !ideal && cfg.safety.visionLossS > 0) {
      const double limit = std::max(cfg.safety.visionLossS, 3.0 / cfg.visionHz + cfg.latencyS + 0.1);
      if (static_cast<double>(t - lastValidNs) / kNsPerS > limit) fault(Fault::VisionLoss);
    }
    // The loop trusts the camera; the encoders check it: the axis position behind the vision
    // feedback (x̂_pos + d̄, or the held measurement) must stay near the encoder reading.
    if (cfg.feedback == FeedbackSource::Vision && !ideal && cfg.safety.visionEncoderUm > 0) {
      for (int a = 0; a < 2; ++a) {
        const double pos = cfg.predictor ? ax[a].predictor.feedback() : ax[a].held;
        if (std::abs(pos - enc.encoder[static_cast<std::size_t>(a)]) > cfg.safety.visionEncoderUm)
          fault(Fault::VisionEncoderMismatch);
      }
    }
  }
  const bool driving = (state == RunState::Running || state == RunState::Paused) && !eStopLatched;
  if (driving) {
    for (int a = 0; a < 3; ++a) {
      AxisLoop& L = ax[a];
      double u = L.pid.step(err[a]);
      if (L.useLeadLag) u = L.leadLag.step(u);
      const AxisGains& g = a == 0 ? cfg.controller.x : (a == 1 ? cfg.controller.y : cfg.controller.theta);
      const double v = a < 2 ? pathVel[a] : 0.0;
      u += g.velocityFeedforward * v / (a < 2 ? kvUmPerSPerV : kvRadPerSPerV);
      volts[a] = std::clamp(u, -cfg.controller.saturationV, cfg.controller.saturationV);
    }
    (void)stage->drive(volts);
  } else {
    stage->stop();
  }

  // Predictor error (eq. 6.16–6.18): ideal feedback x̄ (true, minus the offset) vs ŝ.
  if (cfg.feedback == FeedbackSource::Vision) {
    const Eigen::Vector2d trueBar = targetUm - offsetUm - Eigen::Vector2d(truth.x, truth.y);
    const double ex = trueBar.x() - fb[0], ey = trueBar.y() - fb[1];
    sumPe2 += ex * ex + ey * ey;
    ++peN;
  }

  // Plant and model advance over (t, t + dt].
  stage->advance(dt);
  const auto counts = stage->encoderCounts();
  for (int a = 0; a < 3; ++a) ax[a].predictor.step(volts[a], t + periodNs, counts[static_cast<std::size_t>(a)]);

  // Deviation of the true position from the desired path (geometric errors included).
  const double devUm = path.distanceUm(truth.x - jog.x(), truth.y - jog.y());
  if (!finished) {
    maxDev = std::max(maxDev, devUm);
    sumDev2 += devUm * devUm;
    ++devN;
  }
  // Velocity stops while the path is in progress (speed < 5 % of the mean path speed).
  const double sp = std::hypot(truth.x - prevTruth.x, truth.y - prevTruth.y) / dt;
  speedFilt += (sp - speedFilt) * 0.1;
  prevTruth = truth;
  // Only where the plan itself moves (> 20 % of its mean speed): the plan's own slow turns are not stops.
  const PathPoint pa = path.sample(pathT), pb = path.sample(pathT + 0.01);
  const double planSpeed = std::hypot(pb.xUm - pa.xUm, pb.yUm - pa.yUm) / 0.01;
  if (pathT > 0 && pathT < T && state == RunState::Running && planSpeed > 0.2 * meanPathSpeed) {
    if (moving && speedFilt < 0.05 * meanPathSpeed) {
      ++velocityStops;
      moving = false;
    } else if (!moving && speedFilt > 0.1 * meanPathSpeed) {
      moving = true;
    }
  }

  TickSample& s = last;
  s.tNs = t;
  s.desired = {cmdStage.x(), cmdStage.y(), thetaCmd};
  s.reference = {ref.x(), ref.y(), thetaCmd};
  s.model = {cumShift.x() - ax[0].predictor.modelOutput(), cumShift.y() - ax[1].predictor.modelOutput(),
             ax[2].predictor.modelOutput()};
  s.measured = lastFrame.measured;
  s.correction = {-ax[0].predictor.correction(), -ax[1].predictor.correction(), ax[2].predictor.correction()};
  s.feedback = {fb[0], fb[1], fb[2]};
  s.truth = truth;
  s.voltage = volts;
  s.encoder = enc.encoder;
  s.target = shown.placement;
  s.quality = lastFrame.valid ? lastFrame.quality : 0.0;
  if (tickObs) tickObs(s);

  ++tickIndex;
  // Completion: path end reached and settled (|error| < 1 µm) or the settle time used up.
  if (state == RunState::Running && pathEndReached && !finished) {
    const bool settled = std::abs(err[0]) < 1.0 && std::abs(err[1]) < 1.0;
    if (settled || timeS() - endReachedS >= cfg.settleS) {
      finished = true;
      completionS = timeS();
      state = RunState::Finished;
      stage->stop();
    }
  }
  if (stopRequested && state != RunState::Faulted && state != RunState::Finished) {
    state = RunState::Stopped;
    stage->stop();
  }
  if (state == RunState::Running && timeS() > maxDurationS) state = RunState::Stopped;
}

LoopCore::LoopCore() : impl_(std::make_unique<Impl>()) {}
LoopCore::~LoopCore() = default;

Result<std::unique_ptr<LoopCore>> LoopCore::create(const Setup& setup, const RunConfig& config, bool inlineVision) {
  if (!(config.controlHz >= 10 && config.controlHz <= 100000))
    return Error{"bad_config", "control rate must be in [10, 100000] Hz"};
  if (config.vision != VisionMode::Ideal && !(config.visionHz > 0 && config.visionHz <= config.controlHz))
    return Error{"bad_config", "vision rate must be in (0, control rate] Hz"};
  if (!(config.latencyS >= 0 && config.latencyS < 60)) return Error{"bad_config", "latency must be in [0, 60) s"};
  if (config.targetHz < 0) return Error{"bad_config", "target rate must be ≥ 0"};
  if (config.path.empty()) return Error{"bad_config", "empty path"};
  if (config.protocol == CommandProtocol::DigitalCode && setup.target.pattern != TargetPattern::Crosshair)
    return Error{"bad_config", "the digital-code protocol needs the cross-hairs target"};
  const PathPlan rel = config.path.relativeToStart();
  if (Status s = checkPathLimits(rel, config.safety.path); !s.ok()) return s.error();

  std::unique_ptr<LoopCore> core(new LoopCore());
  Impl& m = *core->impl_;
  m.setup = setup;
  m.cfg = config;
  m.inlineVision = inlineVision;
  m.dt = 1.0 / config.controlHz;
  m.periodNs = static_cast<std::int64_t>(std::llround(kNsPerS / config.controlHz));
  m.path = rel;
  m.splitter = CommandSplitter(setup.lcd, 0.0);
  m.meanPathSpeed = rel.durationS() > 0 ? rel.lengthUm() / rel.durationS() : 0.0;

  XYThetaStageParams sp;
  sp.x.dtS = sp.y.dtS = sp.theta.dtS = m.dt;
  if (config.geometricErrors) {
    try {
      sp.errors = profileGeometricErrors(setup);
    } catch (const std::exception& e) {
      return Error{"bad_config", e.what()};
    }
  }
  m.stage = std::make_unique<SimulatedStageDriver>(sp);
  // The controller's knowledge of the plant (velocity feed-forward and Ĝ) is the configured,
  // possibly calibrated, model; the simulated plant above keeps its own parameters.
  const MotorParams mp = motorFromArx(config.model.x);
  m.kvUmPerSPerV = sp.x.outputPerRad * mp.betaRadPerS2PerV / mp.alphaPerS;
  const MotorParams mpTheta = motorFromArx(sp.x.model.arx);
  m.kvRadPerSPerV = sp.theta.outputPerRad * mpTheta.betaRadPerS2PerV / mpTheta.alphaPerS;

  const AxisGains* gains[3] = {&config.controller.x, &config.controller.y, &config.controller.theta};
  for (int a = 0; a < 3; ++a) {
    SmithPredictorParams pp;
    pp.model = sp.theta.model;
    if (a < 2) pp.model = PlantModel{PlantModelKind::Arx, a == 0 ? config.model.x : config.model.y, {}};
    pp.dtS = m.dt;
    // X/Y: the model output is the axis position (x̄ = x_target − x_offset − x̂_pos); θ: the angle.
    pp.outputPerRad = a < 2 ? sp.x.outputPerRad : sp.theta.outputPerRad;
    // The friction threshold is calibrated for X and Y only; θ keeps the linear model.
    pp.variant = config.controller.encoderAidedModel ? PredictorVariant::EncoderAided
                 : a < 2                             ? config.model.variant
                                                     : PredictorVariant::Linear;
    pp.frictionThresholdV = config.model.frictionThresholdV;
    const double maxDelay = config.latencyS + 2.0 / std::max(config.visionHz, 0.01) + 1.0;
    pp.historyTicks = static_cast<int>(std::min(2e6, std::max(4096.0, maxDelay * config.controlHz)));
    m.ax[a].predictor = SmithPredictor(pp);
    m.ax[a].pid = Pid(pidFrom(*gains[a], config.controller.saturationV, m.dt));
    m.ax[a].useLeadLag = gains[a]->leadS > 0 || gains[a]->lagS > 0;
    m.ax[a].leadLag = LeadLag(LeadLagParams{1.0, gains[a]->leadS, gains[a]->lagS, m.dt});
    m.ax[a].predictor.step(0.0, 0);  // history starts at t = 0 (the model at rest)
  }
  // Start target: the cross-hairs near the LCD centre, at the principal point.
  m.startPlacement.stripeIndex = 3 * (setup.lcd.columns / 2) + 1;
  m.startPlacement.rowIndex = setup.lcd.rows / 2;
  m.shown.placement = m.startPlacement;
  double fvb = config.vision == VisionMode::Ideal ? config.controlHz : config.visionHz;
  if (config.vision != VisionMode::Ideal && config.threading == VisionThreading::SingleLifo && config.latencyS > 0)
    fvb = std::min(fvb, 1.0 / config.latencyS);
  const double ftp = config.targetHz > 0 ? config.targetHz : std::min(0.95 * fvb, 100.0);
  m.slotPeriodS = 1.0 / ftp;
  const double T = rel.durationS();
  m.maxDurationS =
      config.maxDurationS > 0 ? config.maxDurationS : 20.0 * T + 4.0 * (rel.lengthUm() / 98.0 + 10.0) / ftp + 10.0;
  try {
    m.worker = std::make_unique<VisionWorker>(m.setup, config, m.startPlacement);
  } catch (const std::exception& e) {
    return Error{"bad_config", std::string("vision: ") + e.what()};
  }
  return core;
}

void LoopCore::tick() {
  if (done()) return;
  Impl& m = *impl_;
  if (m.pendingParams) {
    m.cfg.controller = m.newParams;
    const AxisGains* g[3] = {&m.cfg.controller.x, &m.cfg.controller.y, &m.cfg.controller.theta};
    for (int a = 0; a < 3; ++a) {
      const double integ = m.ax[a].pid.integralV();
      m.ax[a].pid = Pid(pidFrom(*g[a], m.cfg.controller.saturationV, m.dt));
      (void)integ;  // integrator restarts from zero with new gains (bumpless enough at a tick boundary)
      m.ax[a].useLeadLag = g[a]->leadS > 0 || g[a]->lagS > 0;
      m.ax[a].leadLag = LeadLag(LeadLagParams{1.0, g[a]->leadS, g[a]->lagS, m.dt});
    }
    m.pendingParams = false;
  }
  m.step();
}

bool LoopCore::done() const {
  const RunState s = impl_->state;
  // A latched e-stop keeps the loop alive (drive held at zero) until it is reset or the run is stopped.
  return s == RunState::Finished || s == RunState::Stopped ||
         (s == RunState::Faulted && (!impl_->eStopLatched || impl_->stopRequested));
}
std::int64_t LoopCore::periodNs() const { return impl_->periodNs; }
std::int64_t LoopCore::nowNs() const { return impl_->now(); }
void LoopCore::setStartNs(std::int64_t startNs) {
  Impl& m = *impl_;
  const std::int64_t d = startNs - m.startNs;
  m.startNs = startNs;
  m.nextSlotNs += d;
  m.nextExposureNs += d;
  m.lastValidNs += d;
  // The predictor history was started at 0: restart it at the new time base.
  for (auto& a : m.ax) {
    a.predictor.reset();
    a.predictor.step(0.0, startNs);
  }
}
void LoopCore::pause() {
  if (impl_->state == RunState::Running) impl_->state = RunState::Paused;
}
void LoopCore::resume() {
  if (impl_->state == RunState::Paused) impl_->state = RunState::Running;
}
void LoopCore::stop() { impl_->stopRequested = true; }
void LoopCore::eStop() {
  impl_->eStopLatched = true;
  impl_->fault(Fault::EStop);
}
void LoopCore::resetEStop() {
  if (!impl_->eStopLatched) return;
  impl_->eStopLatched = false;
  impl_->state = RunState::Stopped;
}
void LoopCore::setController(const ControllerParams& p) {
  impl_->newParams = p;
  impl_->pendingParams = true;
}
void LoopCore::jog(int axis, double delta) {
  Impl& m = *impl_;
  if (m.state != RunState::Paused && m.state != RunState::Idle) return;
  if (axis == 0)
    m.jog.x() += delta;
  else if (axis == 1)
    m.jog.y() += delta;
  else if (axis == 2)
    m.jogTheta += delta;
  // Hybrid: re-issue the target for the jogged command at once (the host would do so at its slot).
  if (axis < 2 && m.cfg.protocol == CommandProtocol::Hybrid)
    m.showTarget(m.splitter.split(m.commandAt(m.pathT)), {0, 0}, m.now());
  if (axis < 2 && m.cfg.protocol == CommandProtocol::DigitalCode) m.digitalCmd[axis] += delta;
}

RunState LoopCore::state() const { return impl_->state; }

RunProgress LoopCore::progress() const {
  const Impl& m = *impl_;
  RunProgress p;
  p.state = m.state;
  p.faults = m.faults;
  const double T = m.path.durationS();
  p.fractionDone = T > 0 ? std::clamp(m.pathT / T, 0.0, 1.0) : 1.0;
  p.elapsedS = m.timeS();
  p.etaS = p.fractionDone > 1e-6 ? p.elapsedS * (1 - p.fractionDone) / p.fractionDone : 0.0;
  p.ticks = m.tickIndex;
  p.controlRateHz = 1.0 / m.dt;
  const double el = std::max(p.elapsedS, 1e-9);
  p.cameraFps = static_cast<double>(m.framesCaptured) / el;
  p.fVbHz = static_cast<double>(m.framesDelivered) / el;
  p.fTpHz = static_cast<double>(m.targetChanges) / el;
  return p;
}

RunSummary LoopCore::summary() const {
  const Impl& m = *impl_;
  RunSummary s;
  s.maxDevUm = m.maxDev;
  s.rmsDevUm = m.devN ? std::sqrt(m.sumDev2 / static_cast<double>(m.devN)) : 0.0;
  s.completed = m.finished;
  s.completionS = m.finished ? m.completionS : m.timeS();
  const double el = std::max(s.completionS, 1e-9);
  s.fTpHz = static_cast<double>(m.targetChanges) / el;
  s.fVbHz = static_cast<double>(m.framesDelivered) / std::max(m.timeS(), 1e-9);
  s.predictorErrorRmsUm = m.peN ? std::sqrt(m.sumPe2 / static_cast<double>(m.peN)) : 0.0;
  s.velocityStops = m.velocityStops;
  s.faults = m.faults;
  s.finalState = m.state;
  s.ticks = m.tickIndex;
  s.frames = m.framesDelivered;
  s.codesDecoded = m.codes;
  s.parityErrors = m.parityErrors;
  return s;
}

const TickSample& LoopCore::lastTick() const { return impl_->last; }
void LoopCore::onTick(std::function<void(const TickSample&)> f) { impl_->tickObs = std::move(f); }
void LoopCore::onFrame(std::function<void(const FrameSample&)> f) { impl_->frameObs = std::move(f); }
void LoopCore::setTargetSink(TargetSink* sink) { impl_->sink = sink; }
SpscQueue<FrameJob>& LoopCore::jobs() { return impl_->jobQ; }
SpscQueue<FrameSample>& LoopCore::results() { return impl_->resQ; }
VisionWorker LoopCore::makeWorker() {
  VisionWorker w(impl_->setup, impl_->cfg, impl_->startPlacement);
  if (impl_->threadCamera) w.setCamera(std::move(impl_->threadCamera));
  return w;
}
void LoopCore::setCamera(std::unique_ptr<Camera> camera) {
  if (impl_->inlineVision)
    impl_->worker->setCamera(std::move(camera));
  else
    impl_->threadCamera = std::move(camera);
}

}  // namespace mtp
