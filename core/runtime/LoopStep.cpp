// LoopCore::Impl: one control tick composed of the blocks (see LoopCore.h for the order).
#include <algorithm>
#include <cmath>
#include <limits>

#include "LoopCoreImpl.h"

namespace mtp {

void LoopCore::Impl::fault(Fault f) {
  if (std::find(faults.begin(), faults.end(), f) == faults.end() && faults.size() < faults.capacity())
    faults.push_back(f);
  faultBits |= SafetyMonitor::bit(f);
  if (faultEndS < 0) faultEndS = timeS() + dt;
  state = RunState::Faulted;
  bench.stage->stop();
}

HostSlotInput LoopCore::Impl::hostInput(const std::array<double, 3>& loopPosition) const {
  HostSlotInput in;
  in.path = &path;
  in.jogUm = jog;
  in.running = state == RunState::Running;
  in.waitForLoop = cfg.feedback == FeedbackSource::Vision;
  in.loopPositionUm = {loopPosition[0], loopPosition[1]};
  return in;
}

void LoopCore::Impl::showTarget(std::int64_t t) {
  TargetState s = host.shown();
  s.shownNs = t + 1;  // visible after the frame exposed at this tick
  std::int64_t visibleNs = bench.target ? bench.target->show(s) : s.shownNs;
  if (display) (void)display->show(s);
  host.setShownNs(visibleNs);
  vision.targetShown(visibleNs, ShownTarget{host.cumShiftUm(), s.placement});
  stats.countTargetChange();
}

void LoopCore::Impl::applyFrame(const FrameSample& frame, Eigen::Vector2d shiftAtExposure, const ShownTarget* after,
                                std::int64_t t) {
  FrameSample f = frame;
  if (f.valid && after != nullptr) {
    // The exposure window holds a target change: keep the frame only when one of the two shifts
    // puts the stage where the predictors say it was at the exposure.
    std::optional<int> pick;
    const auto px = ax[0].predictor().modelAt(f.exposureMidNs);
    const auto py = ax[1].predictor().modelAt(f.exposureMidNs);
    if (px.ok() && py.ok() && ax[0].predictor().hasMeasurement() && ax[1].predictor().hasMeasurement())
      pick = pickShownShift({f.measured.x, f.measured.y},
                            {*px + ax[0].predictor().correction(), *py + ax[1].predictor().correction()},
                            shiftAtExposure, after->shiftUm);
    if (!pick) {
      f.valid = false;
    } else if (*pick == 1) {
      shiftAtExposure = after->shiftUm;
      f.target = after->placement;
    }
  }
  stats.countDelivered(f.codeX >= 0, f.parityError);
  lastFrame = f;
  lastFrame.readyNs = t;
  if (frameObs) frameObs(lastFrame);
  if (!f.valid) return;
  lastValidNs = t;
  sawValidFrame = true;
  const double meas[3] = {f.measured.x, f.measured.y, f.measured.theta};
  for (int a = 0; a < 3; ++a) {
    // X/Y: the measured axis position x = (x_target − x_offset) − x̄ at the exposure (eq. 6.1, 6.3).
    const double pos = a < 2 ? shiftAtExposure[a] - meas[a] : meas[a];
    (void)ax[static_cast<std::size_t>(a)].predictor().applyMeasurement(pos, f.exposureMidNs);
    ax[static_cast<std::size_t>(a)].setHeld(pos);
  }
}

void LoopCore::Impl::applyPendingParams() {
  if (!pendingParams) return;
  const ControllerParams& p = *pendingParams;
  const AxisGains* g[3] = {&p.x, &p.y, &p.theta};
  // Validated by setController(): the axes accept them.
  for (std::size_t a = 0; a < 3; ++a) (void)ax[a].setGains(*g[a], p.saturationV);
  cfg.controller = p;
  pendingParams.reset();
}

std::array<double, 3> LoopCore::Impl::stepJog(std::int64_t t, const std::array<double, 3>& loopPosition) {
  if (jogAxes.done()) return {0, 0, 0};
  if ((state != RunState::Paused && state != RunState::Idle) || eStopLatched) {
    jogAxes.hold();  // running again, faulted or e-stopped: no motion carried over
    return {0, 0, 0};
  }
  jogAxes.step(dt);
  const Eigen::Vector2d moved = Eigen::Vector2d(jogAxes.offset(0), jogAxes.offset(1)) - jog;
  jog = {jogAxes.offset(0), jogAxes.offset(1)};
  jogTheta = jogAxes.offset(2);
  if (moved.x() != 0 || moved.y() != 0) {
    // Hybrid: the target for the jogged command (shown only when it changes); digital code: the
    // carried command moves with the jog.
    if (host.reissue(hostInput(loopPosition), pathT)) showTarget(t);
    for (int a = 0; a < 2; ++a)
      if (moved[a] != 0) host.jogDigital(a, moved[a]);
  }
  return {jogAxes.velocity(0), jogAxes.velocity(1), jogAxes.velocity(2)};
}

void LoopCore::Impl::step() {
  const std::int64_t t = now();
  const StageReadout enc = bench.stage->read();
  const bool ideal = cfg.vision == VisionMode::Ideal;
  const bool visionFb = cfg.feedback == FeedbackSource::Vision;

  // 1. Vision (exposure before the host update: the frame sees the target shown up to now).
  if (vision.expose(t, timeS())) stats.countCapture();
  vision.deliver(t, [&](const FrameSample& f, const Eigen::Vector2d& shift, const ShownTarget* after) {
    applyFrame(f, shift, after, t);
  });
  if (lastValidNs == t) encoderAtValid = {enc.encoder[0], enc.encoder[1]};

  // The loop's position estimate per axis (x̂_pos + d̄, or the held measurement).
  std::array<double, 3> loopPos{};
  for (std::size_t a = 0; a < 3; ++a) loopPos[a] = cfg.predictor ? ax[a].predictor().feedback() : ax[a].held();

  // 2. Jog (paused / idle): the ramped offsets advance one period. Host at f_T.P.
  const std::array<double, 3> jogVel = stepJog(t, loopPos);
  const bool running = state == RunState::Running;
  // A free-running hardware camera: a target change inside one of its exposure windows makes that
  // frame ambiguous (the predictor decides, or it is lost). The slot waits until the window has
  // passed (at most its width); the slots keep their f_T.P. grid.
  if (running && t >= nextSlotNs && !vision.inExposureWindow(t)) {
    if (host.slot(t, hostInput(loopPos), pathT)) showTarget(t);
    nextSlotNs += slotPeriodNs;
  }

  // 3. Control. Path progress (hybrid: continuous while the shown target can carry the command).
  const double T = path.durationS();
  Eigen::Vector2d pathVel(0, 0);
  Eigen::Vector2d cmdStage;
  const CommandSplitter& sp = host.splitter();
  auto commandAt = [&](double tau) {
    const PathPoint p = path.sample(tau);
    return Eigen::Vector2d(Eigen::Vector2d(p.xUm, p.yUm) + jog);
  };
  if (cfg.protocol == CommandProtocol::Hybrid) {
    if (running && pathT < T) {
      const double tryT = std::min(T, pathT + dt);
      const Eigen::Vector2d fine = sp.toLcd(commandAt(tryT)) - host.targetUm();
      if (std::abs(fine.x()) <= 2 * sp.stepXUm() && std::abs(fine.y()) <= 2 * sp.stepYUm()) {
        pathVel = (commandAt(tryT) - commandAt(pathT)) / dt;
        pathT = tryT;
      }
    }
    cmdStage = commandAt(pathT);
  } else {
    cmdStage = host.digitalCommandUm() + jog;
    if (running && pathT < T) pathVel = host.digitalVelocity();
  }
  if (!running) pathVel = {jogVel[0], jogVel[1]};  // the jog's velocity feeds forward as the path's does
  if (!pathEndReached && pathT >= T) {
    pathEndReached = true;
    endReachedS = timeS();
  }
  const double thetaCmd = path.sample(pathT).thetaRad + jogTheta;
  pathCommand = {cmdStage.x() - jog.x(), cmdStage.y() - jog.y(), thetaCmd - jogTheta};
  const Eigen::Vector2d cmdLcd = sp.toLcd(cmdStage);
  const Eigen::Vector2d ref =
      cfg.protocol == CommandProtocol::Hybrid ? Eigen::Vector2d(host.targetUm() - cmdLcd) : Eigen::Vector2d(0, 0);
  const Eigen::Vector2d shift = host.cumShiftUm();
  std::array<double, 3> fb{}, err{};
  for (std::size_t a = 0; a < 3; ++a) {
    if (cfg.feedback == FeedbackSource::Encoder) {
      fb[a] = enc.encoder[a];
      err[a] = a < 2 ? cmdLcd[static_cast<int>(a)] - fb[a] : thetaCmd - fb[a];
    } else {
      // ŝ of x̄ = (x_target − x_offset) − (x̂_pos + d̄); error = ŝ − x_ref (= command − position).
      fb[a] = a < 2 ? shift[static_cast<int>(a)] - loopPos[a] : loopPos[a];
      err[a] = a < 2 ? fb[a] - ref[static_cast<int>(a)] : thetaCmd - fb[a];
    }
  }

  // Safety: one table of rules (travel and the drive's faults in every state).
  SafetyInputs in;
  in.driving = (state == RunState::Running || state == RunState::Paused) && !eStopLatched;
  in.errorUm = {err[0], err[1]};
  in.encoder = enc.encoder;
  in.stageFaults = enc.faults;
  in.visionFeedback = visionFb && !ideal;
  in.sinceValidNs = t - lastValidNs;
  in.blindTravelUm = std::hypot(enc.encoder[0] - encoderAtValid[0], enc.encoder[1] - encoderAtValid[1]);
  in.visionPositionUm = {loopPos[0], loopPos[1]};
  in.consecutiveMissed = static_cast<std::uint64_t>(consecutiveMissed);
  std::uint32_t fired = safety.check(in);
  if (linkLost) fired |= SafetyMonitor::bit(Fault::StageLink);
  for (int f = 0; f < kFaultCount; ++f)
    if (fired & (1u << f)) fault(static_cast<Fault>(f));

  std::array<double, 3> volts{0, 0, 0};
  const bool driving = (state == RunState::Running || state == RunState::Paused) && !eStopLatched;
  if (driving) {
    for (std::size_t a = 0; a < 3; ++a)
      volts[a] = ax[a].step(err[a], a < 2 ? pathVel[static_cast<int>(a)] : running ? 0.0 : jogVel[2]);
    if (!bench.stage->drive(volts).ok()) {
      volts = {0, 0, 0};
      fault(Fault::Hardware);
    }
  } else {
    bench.stage->stop();
  }

  // Truth beside the data path: the simulated bench's true pose (hardware: the encoders).
  const Pose2 truth =
      simulation ? simulation->stage().truePose() : Pose2{enc.encoder[0], enc.encoder[1], enc.encoder[2]};
  // Predictor error (eq. 6.16–6.18): ideal feedback x̄ (true, minus the offset) vs ŝ.
  std::array<double, 2> predictorError{std::numeric_limits<double>::quiet_NaN(),
                                       std::numeric_limits<double>::quiet_NaN()};  // no truth: not computed
  if (visionFb && simulation) {
    const Eigen::Vector2d trueBar = host.targetUm() - host.offsetUm() - Eigen::Vector2d(truth.x, truth.y);
    predictorError = {trueBar.x() - fb[0], trueBar.y() - fb[1]};
    stats.addPredictorError(predictorError[0], predictorError[1]);
  }
  // The model advances over (t, t + dt] with the volts applied (eq. 5.12).
  for (std::size_t a = 0; a < 3; ++a)
    ax[a].predictor().step(volts[a], t + periodNs, std::llround(enc.encoder[a] / countUnit[a]));

  stats.addTick(t, truth, Pose2{jog.x(), jog.y(), 0}, pathT, running, finished || state == RunState::Faulted);

  TickSample& s = last;
  s.tNs = t;
  s.desired = {cmdStage.x(), cmdStage.y(), thetaCmd};
  s.reference = {ref.x(), ref.y(), thetaCmd};
  s.model = {shift.x() - ax[0].predictor().modelOutput(), shift.y() - ax[1].predictor().modelOutput(),
             ax[2].predictor().modelOutput()};
  s.measured = lastFrame.measured;
  s.correction = {-ax[0].predictor().correction(), -ax[1].predictor().correction(), ax[2].predictor().correction()};
  s.feedback = {fb[0], fb[1], fb[2]};
  s.truth = truth;
  s.voltage = volts;
  s.encoder = enc.encoder;
  s.target = host.shown().placement;
  s.quality = lastFrame.valid ? lastFrame.quality : 0.0;
  s.predictorErrorUm = predictorError;
  s.faults = faultBits;
  if (tickObs) tickObs(s);

  ++tickIndex;
  if (state == RunState::Faulted && !eStopLatched && !coastEnded) {
    if (coastRefNs < 0 || t - coastRefNs >= 100'000'000) {
      const bool still = coastRefNs >= 0 && std::abs(enc.encoder[0] - coastRef[0]) < 0.1 &&
                         std::abs(enc.encoder[1] - coastRef[1]) < 0.1;
      coastRef = {enc.encoder[0], enc.encoder[1]};
      coastRefNs = t;
      if (still) coastEnded = true;
    }
    if (timeS() - faultEndS >= 1.0) coastEnded = true;
  }
  // Completion: path end reached and settled (|error| < 1 µm) or the settle time used up. With
  // vision feedback a run that never had a valid frame never saw the target: it stops, incomplete.
  if (state == RunState::Running && pathEndReached && !finished) {
    const bool settled = std::abs(err[0]) < 1.0 && std::abs(err[1]) < 1.0;
    if (visionFb && !ideal && !sawValidFrame && (settled || timeS() - endReachedS >= cfg.settleS)) {
      state = RunState::Stopped;
      bench.stage->stop();
    } else if (settled || timeS() - endReachedS >= cfg.settleS) {
      finished = true;
      completionS = timeS();
      state = RunState::Finished;
      bench.stage->stop();
    }
  }
  if (stopRequested && state != RunState::Faulted && state != RunState::Finished) {
    state = RunState::Stopped;
    bench.stage->stop();
  }
  if (state == RunState::Running && timeS() > maxDurationS) state = RunState::Stopped;
}

}  // namespace mtp
