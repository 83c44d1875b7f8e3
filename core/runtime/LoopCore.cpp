// LoopCore: construction, commands and read-outs; the tick itself is in LoopStep.cpp.
#include "mtp/runtime/LoopCore.h"

#include <algorithm>
#include <cmath>

#include "LoopCoreImpl.h"
#include "mtp/command/PathLimits.h"
#include "mtp/runtime/RunAxes.h"
#include "mtp/runtime/RuntimeErrc.h"

namespace mtp {
namespace {

constexpr double kNsPerS = 1e9;

Status checkConfig(const Setup& setup, const RunConfig& c, const Bench& bench, const SimulatedBench* sim) {
  if (!(c.controlHz >= 10 && c.controlHz <= 100000))
    return Error{RuntimeErrc::BadConfig, "control rate must be in [10, 100000] Hz"};
  // Rates below 0.1 Hz would stretch the run's time budget (and history) without bound.
  if (c.vision != VisionMode::Ideal && !(c.visionHz >= 0.1 && c.visionHz <= c.controlHz))
    return Error{RuntimeErrc::BadConfig, "vision rate must be in [0.1, control rate] Hz"};
  if (!(c.latencyS >= 0 && c.latencyS < 60)) return Error{RuntimeErrc::BadConfig, "latency must be in [0, 60) s"};
  if (!(c.targetHz == 0 || (c.targetHz >= 0.1 && c.targetHz <= c.controlHz)))
    return Error{RuntimeErrc::BadConfig, "target rate must be 0 (automatic) or in [0.1, control rate] Hz"};
  if (c.path.empty()) return Error{RuntimeErrc::BadConfig, "empty path"};
  if (c.protocol == CommandProtocol::DigitalCode && setup.target.pattern != TargetPattern::Crosshair)
    return Error{RuntimeErrc::BadConfig, "the digital-code protocol needs the cross-hairs target"};
  if (!bench.stage || !bench.clock) return Error{RuntimeErrc::BadConfig, "the bench has no stage drive or no clock"};
  if (c.vision == VisionMode::Render && !bench.camera)
    return Error{RuntimeErrc::BadConfig, "render vision needs a camera"};
  if (c.vision != VisionMode::Render && !sim)
    return Error{RuntimeErrc::BadConfig, "'" + toString(c.vision) + "' vision exists only on the simulated bench"};
  return LoopCore::checkController(c.controller, c.controlHz);
}

}  // namespace

LoopCore::LoopCore() = default;
LoopCore::~LoopCore() = default;

Status LoopCore::checkController(const ControllerParams& p, double controlHz) {
  const double dt = 1.0 / controlHz;
  const AxisGains* g[3] = {&p.x, &p.y, &p.theta};
  const char* names[3] = {"x", "y", "theta"};
  for (int a = 0; a < 3; ++a) {
    if (Status s = AxisLoop::validate(*g[a], p.saturationV, dt); !s.ok())
      return Error{RuntimeErrc::BadConfig, std::string("controller.") + names[a] + ": " + s.error().message};
  }
  return Ok{};
}

Result<std::unique_ptr<LoopCore>> LoopCore::create(const Setup& setup, const RunConfig& config, const Bench& bench,
                                                   const SimulatedBench* sim, bool inlineVision) {
  if (Status s = checkConfig(setup, config, bench, sim); !s.ok()) return s.error();
  const PathPlan rel = config.path.relativeToStart();
  if (Status s = checkPathLimits(rel, config.safety.path); !s.ok()) return s.error();
  const double dt = 1.0 / config.controlHz;
  auto axes = RunAxes::create(config);
  if (!axes.ok()) return axes.error();

  TargetPlacement start;  // the cross-hairs near the LCD centre, at the principal point
  start.stripeIndex = 3 * (setup.lcd.columns / 2) + 1;
  start.rowIndex = setup.lcd.rows / 2;
  const double ftp = targetPatternRateHz(config);
  HostProtocolParams hp{config.protocol, setup.lcd, setup.target.offsetCode, start, 1.0 / ftp};

  std::unique_ptr<VisionWorker> worker;
  if (inlineVision) {
    try {
      worker = std::make_unique<VisionWorker>(setup, config, bench.camera, sim ? &sim->modelSensor() : nullptr);
    } catch (const std::exception& e) {
      return Error{RuntimeErrc::BadConfig, std::string("vision: ") + e.what()};
    }
  }
  const SafetyRules rules = SafetyRules::forRun(config, rel);

  std::unique_ptr<LoopCore> core(new LoopCore());
  core->impl_ = std::make_unique<Impl>(setup, config, bench, sim, rel, HostProtocol(hp), std::move(axes).value(), rules,
                                       std::move(worker));
  Impl& m = *core->impl_;
  m.dt = dt;
  m.periodNs = static_cast<std::int64_t>(std::llround(kNsPerS / config.controlHz));
  m.slotPeriodNs = static_cast<std::int64_t>(std::llround(kNsPerS / ftp));
  m.countUnit = RunAxes::unitsPerCount();
  for (auto& a : m.ax) a.predictor().step(0.0, 0);  // history starts at t = 0 (the model at rest)
  const double T = rel.durationS();
  m.maxDurationS =
      config.maxDurationS > 0 ? config.maxDurationS : 20.0 * T + 4.0 * (rel.lengthUm() / 98.0 + 10.0) / ftp + 10.0;
  // The start target is on the LCD from the start.
  TargetState s0 = m.host.shown();
  s0.shownNs = 0;
  if (bench.target) (void)bench.target->show(s0);
  m.vision.targetShown(0, ShownTarget{m.host.cumShiftUm(), s0.placement});
  return core;
}

void LoopCore::tick() {
  if (done()) return;
  impl_->applyPendingParams();
  impl_->step();
  impl_->consecutiveMissed = 0;
}

void LoopCore::skipTicks(std::int64_t missed) {
  if (missed <= 0 || done()) return;
  Impl& m = *impl_;
  m.tickIndex += static_cast<std::uint64_t>(missed);
  m.consecutiveMissed += missed;
  m.stats.addMissedTicks(static_cast<std::uint64_t>(missed));
}

void LoopCore::addLateness(double latenessUs) { impl_->stats.addLateness(latenessUs); }
void LoopCore::linkLost() { impl_->linkLost = true; }

bool LoopCore::done() const {
  const RunState s = impl_->state;
  // A latched e-stop keeps the loop alive (drive held at zero) until it is reset or the run is stopped.
  // Any other fault keeps it ticking (drive at zero, recorded) until the stage is still.
  return s == RunState::Finished || s == RunState::Stopped ||
         (s == RunState::Faulted &&
          (impl_->eStopLatched ? impl_->stopRequested : impl_->coastEnded || impl_->stopRequested));
}
std::int64_t LoopCore::periodNs() const { return impl_->periodNs; }
std::int64_t LoopCore::nowNs() const { return impl_->now(); }

void LoopCore::setStartNs(std::int64_t startNs) {
  Impl& m = *impl_;
  const std::int64_t d = startNs - m.startNs;
  m.startNs = startNs;
  m.nextSlotNs += d;
  m.lastValidNs += d;
  m.vision.shiftTime(d);
  m.vision.targetShown(startNs, ShownTarget{m.host.cumShiftUm(), m.host.shown().placement});
  // The predictor history was started at 0: restart it at the new time base.
  for (auto& a : m.ax) {
    a.predictor().reset();
    a.predictor().step(0.0, startNs);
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
  Impl& m = *impl_;
  if (!m.eStopLatched) {
    const Pose2 p = m.simulation ? m.simulation->stage().truePose() : m.last.truth;
    m.stats.noteEStop(m.now(), p);
    m.last.truth = p;
  }
  m.eStopLatched = true;
  m.fault(Fault::EStop);
}
void LoopCore::resetEStop() {
  if (!impl_->eStopLatched) return;
  impl_->eStopLatched = false;
  impl_->state = RunState::Stopped;
}

Status LoopCore::setController(const ControllerParams& p) {
  if (Status s = checkController(p, impl_->cfg.controlHz); !s.ok()) return s;
  impl_->pendingParams = p;
  return Ok{};
}

void LoopCore::jog(int axis, double delta) {
  Impl& m = *impl_;
  ++m.jogCommands;
  if (m.state != RunState::Paused && m.state != RunState::Idle) return;
  if (m.eStopLatched) return;
  m.jogAxes.moveBy(axis, delta);
}

void LoopCore::jogTo(int axis, double position) {
  Impl& m = *impl_;
  ++m.jogCommands;
  if ((m.state != RunState::Paused && m.state != RunState::Idle) || m.eStopLatched) return;
  if (axis < 0 || axis > 2) return;
  m.jogAxes.moveTo(axis, position - m.pathCommand[static_cast<std::size_t>(axis)]);
}

void LoopCore::jogStop(int axis) {
  ++impl_->jogCommands;
  impl_->jogAxes.stop(axis);
}

Status LoopCore::setJogLimits(int axis, const JogLimits& limits) {
  ++impl_->jogCommands;
  return impl_->jogAxes.setLimits(axis, limits);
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
  p.ticks = m.tickIndex;  // schedule slots passed, executed or skipped
  p.controlRateHz = 1.0 / m.dt;
  p.jogging = !m.jogAxes.done();
  p.jogCommands = m.jogCommands;
  const double el = std::max(p.elapsedS, 1e-9);
  p.cameraFps = static_cast<double>(m.stats.framesCaptured()) / el;
  p.fVbHz = static_cast<double>(m.stats.framesDelivered()) / el;
  p.fTpHz = static_cast<double>(m.stats.targetChanges()) / el;
  const LatenessHistogram& l = m.stats.lateness();
  if (l.count() > 0) {
    p.jitterMedianUs = l.quantileUs(0.5);
    p.jitterP99Us = l.quantileUs(0.99);
    p.jitterMaxUs = l.maxUs();
  }
  return p;
}

RunSummary LoopCore::summary() const {
  const Impl& m = *impl_;
  RunSummary s;
  s.completed = m.finished;
  s.completionS = m.finished ? m.completionS : (m.faultEndS >= 0 && !m.eStopLatched ? m.faultEndS : m.timeS());
  m.stats.fill(s, m.timeS(), s.completionS);
  s.faults = m.faults;
  s.finalState = m.state;
  s.ticks = m.tickIndex - s.missedTicks;  // ticks executed (skipped ones are in missedTicks)
  return s;
}

const TickSample& LoopCore::lastTick() const { return impl_->last; }
void LoopCore::onTick(std::function<void(const TickSample&)> f) { impl_->tickObs = std::move(f); }
void LoopCore::onFrame(std::function<void(const FrameSample&)> f) { impl_->frameObs = std::move(f); }
void LoopCore::setDisplay(TargetSink* display) {
  impl_->display = display;
  if (display) (void)display->show(impl_->host.shown());
}
void LoopCore::setCamera(Camera* camera) { impl_->bench.camera = camera; }
SpscQueue<FrameJob>& LoopCore::jobs() { return impl_->vision.jobs(); }
SpscQueue<FrameSample>& LoopCore::results() { return impl_->vision.results(); }
VisionWorker LoopCore::makeWorker() const {
  const Impl& m = *impl_;
  return VisionWorker(m.setup, m.cfg, m.bench.camera, m.simulation ? &m.simulation->modelSensor() : nullptr);
}

}  // namespace mtp
