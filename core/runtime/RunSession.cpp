#include "mtp/runtime/RunSession.h"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/prctl.h>

#include <algorithm>
#include <chrono>
#include <functional>

#include "mtp/hw/CameraSource.h"
#include "mtp/runtime/LoopCore.h"
#include "mtp/runtime/RunBench.h"
#include "mtp/runtime/RuntimeErrc.h"
#include "mtp/sim/SimulatedBench.h"

namespace mtp {
namespace {

std::int64_t monoNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

}  // namespace

struct RunSession::Impl {
  Setup setup;
  RunConfig config;
  std::unique_ptr<SimulatedBench> simulation;  // the simulated bench (null on a hardware bench)
  Bench bench;                                 // the bench the loop runs on
  std::unique_ptr<Camera> hardware;            // RunConfig::cameraSource, once attached
  std::unique_ptr<LoopCore> core;
  std::jthread control;
  std::jthread vision;
  std::atomic<bool> running{false};
  std::atomic<bool> started{false};
  std::atomic<bool> gate{false};  // opened by start() once the control thread's priority is set

  std::mutex cmdMutex;  // guards cmds (short critical sections only)
  std::vector<std::function<void(LoopCore&)>> cmds;

  mutable std::mutex snapMutex;  // guards the snapshots below
  RunProgress progress;
  RunSummary summary;
  std::atomic<bool> realtimePriority{false};  // written by start(), read by the control thread
  std::atomic<bool> memoryLocked{false};
  std::atomic<bool> visionRealtimePriority{false};  // written by start()

  // Latest frame for viewers: the vision thread swaps a new pointer in under liveMutex (try_lock:
  // it never waits; readers hold the lock only for a pointer copy).
  mutable std::mutex liveMutex;
  std::shared_ptr<const LiveFrame> live;
  double liveRateHz = 30.0;
  std::string cameraDescription;
  bool hardwareCamera = false;
  bool cameraAttached = false;  // config.cameraSource is open (or not needed)

  void post(std::function<void(LoopCore&)> f) {
    std::lock_guard<std::mutex> lock(cmdMutex);
    cmds.push_back(std::move(f));
  }
};

RunSession::RunSession(const Setup& setup, const RunConfig& config) : impl_(std::make_unique<Impl>()) {
  impl_->setup = setup;
  impl_->config = config;
}

RunSession::~RunSession() {
  if (impl_) {
    impl_->control.request_stop();
    impl_->vision.request_stop();
    if (impl_->control.joinable()) impl_->control.join();
    if (impl_->vision.joinable()) impl_->vision.join();
  }
}

Result<std::unique_ptr<RunSession>> RunSession::create(const Setup& setup, const RunConfig& config,
                                                       CameraOpening opening) {
  if (!config.cameraSource.empty() && config.vision != VisionMode::Render)
    return Error{RuntimeErrc::BadConfig,
                 "a hardware camera needs render vision (the real estimator), not '" + toString(config.vision) + "'"};
  if (!config.cameraSource.empty() && config.pacing != Pacing::RealTime)
    return Error{RuntimeErrc::BadConfig,
                 "a hardware camera needs real-time pacing (it stamps frames on the wall clock)"};
  if (config.pacing == Pacing::Device)
    return Error{RuntimeErrc::BadConfig,
                 "device pacing needs a hardware stage drive that owns the clock (none is configured)"};
  auto sim = makeRunBench(setup, config, config.pacing == Pacing::RealTime);
  if (!sim.ok()) return sim.error();
  std::unique_ptr<RunSession> s(new RunSession(setup, config));
  s->impl_->simulation = std::move(sim).value();
  if (Status b = s->build(s->impl_->simulation->bench()); !b.ok()) return b.error();
  s->impl_->cameraDescription = config.vision == VisionMode::Render ? "synthetic camera" : "";
  s->impl_->hardwareCamera = !config.cameraSource.empty();
  s->impl_->cameraAttached = config.cameraSource.empty();
  if (!config.cameraSource.empty() && opening == CameraOpening::Now) {
    auto cam = openCamera(config.cameraSource, config.cameraExposureS);
    if (!cam.ok()) return cam.error();
    if (Status a = s->attachCamera(std::move(cam).value()); !a.ok()) return a.error();
  }
  return s;
}

Result<std::unique_ptr<RunSession>> RunSession::create(const Setup& setup, const RunConfig& config,
                                                       const Bench& hardware) {
  if (config.pacing == Pacing::VirtualClock)
    return Error{RuntimeErrc::BadConfig,
                 "a hardware bench runs in real time or on the device's clock, not a virtual clock"};
  if (!config.cameraSource.empty())
    return Error{RuntimeErrc::BadConfig,
                 "a hardware bench brings its own camera (RunConfig::cameraSource must be empty)"};
  std::unique_ptr<RunSession> s(new RunSession(setup, config));
  if (Status b = s->build(hardware); !b.ok()) return b.error();
  s->impl_->cameraDescription = hardware.camera ? hardware.camera->describe() : "";
  s->impl_->hardwareCamera = hardware.camera != nullptr;
  s->impl_->cameraAttached = true;
  return s;
}

Status RunSession::build(const Bench& bench) {
  // Threads run the vision role on its own thread (except ideal vision: every tick, inline).
  const RunConfig& c = impl_->config;
  const bool inlineVision = c.pacing == Pacing::VirtualClock || c.vision == VisionMode::Ideal;
  auto core = LoopCore::create(impl_->setup, c, bench, impl_->simulation.get(), inlineVision);
  if (!core.ok()) return core.error();
  impl_->core = std::move(core).value();
  impl_->bench = bench;
  return Ok{};
}

Status RunSession::attachCamera(std::unique_ptr<Camera> camera) {
  if (impl_->started) return Error{RuntimeErrc::AlreadyStarted, "the camera must be attached before start()"};
  if (impl_->config.cameraSource.empty())
    return Error{RuntimeErrc::BadConfig, "this run has no hardware camera (RunConfig::cameraSource is empty)"};
  if (!camera) return Error{RuntimeErrc::CameraNone, "no camera given for '" + impl_->config.cameraSource + "'"};
  impl_->cameraDescription = camera->describe();
  impl_->hardware = std::move(camera);
  impl_->core->setCamera(impl_->hardware.get());
  impl_->cameraAttached = true;
  return Ok{};
}

Status RunSession::start() {
  if (!impl_->cameraAttached)
    return Error{RuntimeErrc::CameraNone,
                 "the camera '" + impl_->config.cameraSource + "' was not opened (attachCamera)"};
  if (impl_->started.exchange(true)) return Error{RuntimeErrc::AlreadyStarted, "the run was already started"};
  impl_->running = true;
  LoopCore& core = *impl_->core;
  core.onTick([this](const TickSample& s) { ticks_.tryPush(s); });
  core.onFrame([this](const FrameSample& f) { frames_.tryPush(f); });
  const bool threadedVision =
      !(impl_->config.pacing == Pacing::VirtualClock || impl_->config.vision == VisionMode::Ideal);
  const bool threads = impl_->config.pacing != Pacing::VirtualClock;
  if (threads) {
    // Pages of the loop stay in memory (no page fault in a tick); refused without the privilege.
    // Once per process (locking a large process takes a while): before the time base is taken.
    static const bool locked = mlockall(MCL_CURRENT | MCL_FUTURE) == 0;
    impl_->memoryLocked = locked;
  }
  // The control thread waits at its gate until it has its real-time priority: its first ticks must
  // not run at normal priority while this thread creates the vision thread (on a device's clock,
  // a few ms of a loaded machine's normal scheduling trip the device's watchdog). It takes the
  // time base itself, past the gate: this (normal-priority) thread may be held off between
  // creating it and opening the gate, which must not count as missed ticks.
  impl_->control = std::jthread([this, threads](std::stop_token st) {
    impl_->gate.wait(false);
    if (threads) {
      const std::int64_t t0 = impl_->simulation ? monoNs() : impl_->bench.clock->nowNs();
      if (impl_->simulation) impl_->simulation->startAt(t0);
      impl_->core->setStartNs(t0);
    }
    controlThread(st);
  });
  if (threads) {
    sched_param sp{};
    sp.sched_priority = 80;
    impl_->realtimePriority = pthread_setschedparam(impl_->control.native_handle(), SCHED_FIFO, &sp) == 0;
  }
  impl_->gate = true;
  impl_->gate.notify_all();
  if (threadedVision) {
    impl_->vision = std::jthread([this](std::stop_token st) { visionThread(st); });
    if (threads) {
      // The vision role at real-time priority below the control thread's (a loaded host's normal
      // threads must not hold a frame back for longer than the vision-loss rule allows); it waits
      // on the camera or sleeps between jobs, so it takes only what its frames need.
      sched_param vp{};
      vp.sched_priority = kVisionPriority;
      impl_->visionRealtimePriority = pthread_setschedparam(impl_->vision.native_handle(), SCHED_FIFO, &vp) == 0;
    }
  }
  return Ok{};
}

void RunSession::controlThread(std::stop_token st) {
  Impl& m = *impl_;
  LoopCore& core = *m.core;
  BenchClock& clock = *m.bench.clock;
  const bool realtime = m.config.pacing != Pacing::VirtualClock;
  if (realtime) (void)prctl(PR_SET_TIMERSLACK, 1000UL);  // 1 µs wake-up slack instead of 50 µs
  auto publish = [&] {
    RunProgress p = core.progress();
    RunSummary s = core.summary();
    if (realtime && p.elapsedS > 0) p.controlRateHz = static_cast<double>(p.ticks) / p.elapsedS;
    s.realtimePriority = m.realtimePriority;
    s.memoryLocked = m.memoryLocked;
    p.droppedSamples = ticks_.dropped();
    std::lock_guard<std::mutex> lock(m.snapMutex);
    m.progress = p;
    m.summary = s;
  };
  std::uint64_t n = 0;
  while (!st.stop_requested() && !core.done()) {
    // An absolute wait for the tick's time (a simulated bench's clock also advances the plant to
    // it). A late wake-up skips the ticks it missed: they are counted, never replayed.
    const std::int64_t due = core.nowNs();
    const ClockWait w = clock.waitUntil(due, core.periodNs());
    if (realtime) {
      core.addLateness(static_cast<double>(w.nowNs - due - w.missed * core.periodNs()) * 1e-3);
      if (w.missed > 0) {
        core.skipTicks(w.missed);
        (void)clock.waitUntil(core.nowNs(), core.periodNs());
      }
    }
    {
      // The safe point, between two ticks, after the wait: a command posted while the loop waited
      // (an e-stop) acts in the tick of the frame that ended the wait, not one period later.
      std::lock_guard<std::mutex> lock(m.cmdMutex);
      for (auto& c : m.cmds) c(core);
      m.cmds.clear();
    }
    if (w.timedOut) core.linkLost();
    core.tick();
    if (++n % 200 == 0) publish();
  }
  publish();
  m.running = false;
}

void RunSession::visionThread(std::stop_token st) {
  Impl& m = *impl_;
  VisionWorker worker = m.core->makeWorker();
  const bool lifo = m.config.threading == VisionThreading::SingleLifo;
  const std::int64_t latNs = static_cast<std::int64_t>(m.config.latencyS * 1e9);
  std::vector<FrameJob> batch;
  const bool publish = m.liveRateHz > 0 && m.config.vision == VisionMode::Render;
  const std::int64_t livePeriodNs = publish ? static_cast<std::int64_t>(1e9 / m.liveRateHz) : 0;
  std::int64_t lastLiveNs = 0;
  std::uint64_t sequence = 0;
  while (!st.stop_requested() && m.running) {
    batch.clear();
    m.core->jobs().drain(batch);
    if (batch.empty()) {
      std::this_thread::sleep_for(std::chrono::microseconds(200));
      continue;
    }
    // LIFO (Fig 5.6): only the latest frame is processed, older ones are lost; FIFO: all, in order.
    const std::size_t first = lifo ? batch.size() - 1 : 0;
    for (std::size_t i = first; i < batch.size(); ++i) {
      // Only frames that will be published pay for the overlay and the LiveFrame.
      std::shared_ptr<LiveFrame> view;
      if (publish && (lastLiveNs == 0 || monoNs() - lastLiveNs >= livePeriodNs)) view = std::make_shared<LiveFrame>();
      FrameSample f = worker.process(batch[i], view.get());
      if (view) {
        view->sequence = ++sequence;
        std::unique_lock<std::mutex> lock(m.liveMutex, std::try_to_lock);
        if (lock.owns_lock()) {
          m.live = std::move(view);  // the previous frame is released by its last reader
          lastLiveNs = monoNs();
        }
      }
      if (view && m.simulation) view->truth = m.simulation->stage().truePoseAt(batch[i].exposureMidNs);
      const std::int64_t ready = batch[i].exposureMidNs + latNs;
      while (!st.stop_requested() && monoNs() < ready)
        std::this_thread::sleep_until(std::chrono::steady_clock::time_point(std::chrono::nanoseconds(ready)));
      f.readyNs = std::max(ready, monoNs());
      m.core->results().tryPush(f);
    }
  }
}

void RunSession::setTargetSink(TargetSink* sink) {
  if (!impl_->started) impl_->core->setDisplay(sink);
}

void RunSession::pause() {
  impl_->post([](LoopCore& c) { c.pause(); });
}
void RunSession::resume() {
  impl_->post([](LoopCore& c) { c.resume(); });
}
void RunSession::stop() {
  impl_->post([](LoopCore& c) { c.stop(); });
}
void RunSession::eStop() {
  impl_->post([](LoopCore& c) { c.eStop(); });
}
void RunSession::resetEStop() {
  impl_->post([](LoopCore& c) { c.resetEStop(); });
}
Status RunSession::setController(const ControllerParams& p) {
  if (Status s = LoopCore::checkController(p, impl_->config.controlHz); !s.ok()) return s;
  impl_->post([p](LoopCore& c) { (void)c.setController(p); });
  return Ok{};
}
void RunSession::jog(Axis axis, double delta) {
  impl_->post([axis, delta](LoopCore& c) { c.jog(static_cast<int>(axis), delta); });
}

void RunSession::jogTo(Axis axis, double position) {
  impl_->post([axis, position](LoopCore& c) { c.jogTo(static_cast<int>(axis), position); });
}

void RunSession::jogStop(Axis axis) {
  impl_->post([axis](LoopCore& c) { c.jogStop(static_cast<int>(axis)); });
}

Status RunSession::setJogLimits(Axis axis, const JogLimits& limits) {
  JogProfile check;
  if (Status s = check.setLimits(limits); !s) return s;
  impl_->post([axis, limits](LoopCore& c) { (void)c.setJogLimits(static_cast<int>(axis), limits); });
  return Ok{};
}

bool RunSession::running() const { return impl_->running; }

void RunSession::setLiveFrameRateHz(double hz) {
  if (!impl_->started && hz >= 0 && hz < 1e6) impl_->liveRateHz = hz;
}

std::shared_ptr<const LiveFrame> RunSession::latestFrame() const {
  std::lock_guard<std::mutex> lock(impl_->liveMutex);
  return impl_->live;
}

std::string RunSession::cameraDescription() const { return impl_->cameraDescription; }
bool RunSession::hardwareCamera() const { return impl_->hardwareCamera; }
SimulatedBench* RunSession::simulatedBench() const { return impl_->simulation.get(); }
bool RunSession::realtimePriority() const { return impl_->realtimePriority; }
bool RunSession::memoryLocked() const { return impl_->memoryLocked; }
bool RunSession::visionRealtimePriority() const { return impl_->visionRealtimePriority; }

void RunSession::wait() {
  if (impl_->control.joinable()) impl_->control.join();
  impl_->running = false;
  if (impl_->vision.joinable()) {
    impl_->vision.request_stop();
    impl_->vision.join();
  }
}

RunProgress RunSession::progress() const {
  std::lock_guard<std::mutex> lock(impl_->snapMutex);
  return impl_->progress;
}

RunSummary RunSession::summary() const {
  std::lock_guard<std::mutex> lock(impl_->snapMutex);
  return impl_->summary;
}

}  // namespace mtp
