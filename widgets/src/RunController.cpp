#include "mtp/widgets/RunController.h"

#include <QDateTime>
#include <QDir>
#include <QStandardPaths>
#include <chrono>
#include <mutex>
#include <optional>
#include <system_error>
#include <thread>

#include "mtp/GitHash.h"
#include "mtp/hw/CameraSource.h"
#include "mtp/hw/HwErrc.h"
#include "mtp/runtime/RunConfigProfile.h"
#include "mtp/runtime/RuntimeErrc.h"
#include "mtp/widgets/EStopState.h"
#include "mtp/widgets/WorkbenchErrc.h"

namespace mtp {

namespace {
bool isActive(RunState s) { return s == RunState::Running || s == RunState::Paused; }
}  // namespace

// A start waiting for its camera. The opening thread is detached and shares only `result` with the
// GUI thread: a device that never answers leaves a thread blocked in the back-end, never the GUI,
// and a late answer (after a timeout or cancel) is released with the last reference.
struct RunController::PendingCamera {
  struct Result {
    std::mutex mutex;
    bool done = false;
    std::unique_ptr<Camera> camera;
    Error error;
  };
  std::shared_ptr<Result> result = std::make_shared<Result>();
  std::unique_ptr<RunSession> session;         // created (validated), not started; null on the StageLink stage
  std::unique_ptr<StageLinkBench> stageBench;  // the StageLink stage's bench, waiting for the camera
  RunConfig config;
  RunRecording recording;
  QString source;
  std::chrono::steady_clock::time_point deadline;
};

RunController::RunController(const Setup& setup, QObject* parent, EStopState* eStop)
    : QObject(parent),
      setup_(setup),
      profileConfig_(applyProfile(setup)),
      controller_(profileConfig_.controller),
      cameraOpenTimeoutS_(kCameraOpenTimeoutS),
      runDir_(QStandardPaths::writableLocation(QStandardPaths::AppDataLocation) + QStringLiteral("/runs")) {
  drainTimer_.setTimerType(Qt::PreciseTimer);
  drainTimer_.setInterval(1000 / kDrainHz);
  connect(&drainTimer_, &QTimer::timeout, this, &RunController::drain);
  drainTimer_.start();
  eStopState_ = eStop ? eStop : EStopState::application();
  connect(eStopState_, &EStopState::changed, this, &RunController::onEStopChanged);
  tickBuf_.reserve(4096);
  frameBuf_.reserve(256);
}

// stop() ends the run in every state (an e-stopped one too), so the session's destructor joins
// threads that are already ending.
RunController::~RunController() {
  pending_.reset();
  if (session_) session_->stop();
  session_.reset();
  finishRecording();  // a run still going when the window closes is recorded as aborted
}

void RunController::finishRecording() {
  if (!recorder_) return;
  const RunSummary summary = session_ ? session_->summary() : RunSummary{};
  const nlohmann::json record = RunRecorder::summaryRecord(summary, runConfig_.feedback == FeedbackSource::Vision);
  if (recording_.beforeFinish) recording_.beforeFinish(*recorder_, summary);
  recording_ = RunRecording{};
  if (Status st = recorder_->finish(summary, record); !st.ok())
    emit message(tr("run file %1: %2").arg(runFile_, QString::fromStdString(st.error().message)));
  recorder_.reset();
}

void RunController::setSetup(const Setup& setup) {
  RunConfig base = applyProfile(setup);  // throws before anything changes
  cancelPending(tr("cancelled: the profile changed"));
  setup_ = setup;
  profileConfig_ = std::move(base);
  controller_ = profileConfig_.controller;
}

void RunController::setCameraOpenTimeoutS(double s) {
  if (s > 0 && s <= 3600) cameraOpenTimeoutS_ = s;
}

bool RunController::active() const { return session_ && isActive(progress_.state); }

Status RunController::start(const RunConfig& configIn, RunRecording recording) {
  if (eStopLatched())
    return Status::fail(WorkbenchErrc::EStopLatched, "the e-stop is latched: reset it before starting");
  if (!startingHold_) endHold();  // Start replaces a hold run
  if (active()) return Status::fail(WorkbenchErrc::RunActive, "a run is already active");
  if (pending_) return Status::fail(WorkbenchErrc::CameraConnecting, "a camera is still connecting (stop cancels it)");
  if (session_) {
    drain();
    finishRecording();
    session_.reset();
  }
  RunConfig config = configIn;
  config.controller = controller_;
  if (stage_) return startOnStage(config, std::move(recording));
  const bool hardware = !config.cameraSource.empty();
  // Validated here, on the GUI thread (no device is touched): a refused config is refused at once.
  auto created = RunSession::create(setup_, config, hardware ? CameraOpening::Later : CameraOpening::Now);
  if (!created) return created.error();
  if (!hardware) return launch(std::move(created).value(), config, std::move(recording));

  auto pending = std::make_unique<PendingCamera>();
  pending->session = std::move(created).value();
  pending->config = config;
  pending->recording = std::move(recording);
  return openCameraFor(std::move(pending));
}

Status RunController::openCameraFor(std::unique_ptr<PendingCamera> pending) {
  const RunConfig& config = pending->config;
  pending->source = QString::fromStdString(config.cameraSource);
  pending->deadline =
      std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                             std::chrono::duration<double>(cameraOpenTimeoutS_ + kCameraGraceS));
  try {
    std::thread([result = pending->result, source = config.cameraSource, exposure = config.cameraExposureS,
                 timeout = cameraOpenTimeoutS_] {
      auto cam = openCamera(source, exposure, timeout);
      std::lock_guard<std::mutex> lock(result->mutex);
      if (cam.ok())
        result->camera = std::move(cam).value();
      else
        result->error = cam.error();
      result->done = true;
    }).detach();
  } catch (const std::system_error& e) {
    return Status::fail(HwErrc::CameraOpen, std::string("cannot start the camera thread: ") + e.what());
  }
  const QString source = pending->source;
  pending_ = std::move(pending);
  emit connectingChanged(true, source);
  emit message(tr("connecting to camera %1 …").arg(source));
  return Ok{};
}

Status RunController::startOnStage(RunConfig config, RunRecording recording) {
  if (stage_->linkLost())
    return Status::fail(WorkbenchErrc::StageLink,
                        "the StageLink link is lost (" + stage_->linkError() + "): reconnect it (Hardware → Stage…)");
  config.vision = VisionMode::Render;  // the camera sees the LCD where the encoders put the stage
  config.pacing = Pacing::Device;
  stageBench_.reset();
  auto bench = StageLinkBench::forRun(stage_, setup_, config);
  if (!bench) return bench.error();
  if (!config.cameraSource.empty()) {
    // A hardware camera watches the device's stage: opened off the GUI thread as for the simulated
    // stage, then attached to this bench (its frames on the host clock, the device's samples mapped
    // onto it: runtime/StageLinkBench.h); pollCamera() creates and launches the session.
    auto pending = std::make_unique<PendingCamera>();
    pending->stageBench = std::move(bench).value();
    pending->config = config;
    pending->recording = std::move(recording);
    return openCameraFor(std::move(pending));
  }
  auto created = RunSession::create(setup_, config, bench.value()->bench());
  if (!created) return created.error();
  stageBench_ = std::move(bench).value();
  stage_->clearFaults();  // starting is the operator's acknowledgement, as connecting is
  const Status s = launch(std::move(created).value(), config, std::move(recording));
  if (s) recordEvent("stage", stage_->describe());
  return s;
}

Status RunController::launch(std::unique_ptr<RunSession> session, const RunConfig& config, RunRecording recording) {
  // Every run is recorded (nothing lost): no run without its run file.
  if (!QDir().mkpath(runDir_))
    return Status::fail(WorkbenchErrc::RunFile, "cannot create the run folder " + runDir_.toStdString());
  const QString file =
      runDir_ + QStringLiteral("/run-%1.mtprun")
                    .arg(QDateTime::currentDateTimeUtc().toString(QStringLiteral("yyyyMMdd-HHmmss-zzz")));
  auto rec = RunRecorder::open(file.toStdString(), setup_, config, MTP_VERSION, MTP_GIT_HASH,
                               std::move(recording.parameters), false, recording.kind);
  if (!rec) return rec.error();
  session_ = std::move(session);
  runConfig_ = config;
  holdRun_ = false;
  jogSent_ = 0;
  lastDesired_ = Pose2{};
  if (sink_) session_->setTargetSink(sink_);
  session_->setLiveFrameRateHz(kLiveFrameHz);
  liveSequence_ = 0;
  const Status started = session_->start();
  if (!started) {
    session_.reset();
    (void)rec.value()->finish(RunSummary{}, nlohmann::json{{"error", started.error().message}});
    return started;
  }
  recorder_ = std::move(rec.value());
  recording_ = std::move(recording);
  runFile_ = file;
  endReported_ = false;
  progress_ = session_->progress();
  emit progressChanged(progress_);
  emit message(tr("run started: %1").arg(QString::fromStdString(config.path.name)));
  return Ok{};
}

void RunController::pollCamera() {
  if (!pending_) return;
  std::unique_ptr<Camera> camera;
  std::optional<Error> error;
  {
    PendingCamera::Result& r = *pending_->result;
    std::lock_guard<std::mutex> lock(r.mutex);
    if (r.done) {
      if (r.camera)
        camera = std::move(r.camera);
      else
        error = r.error;
    }
  }
  if (!camera && !error) {
    if (std::chrono::steady_clock::now() < pending_->deadline) return;
    error = Error{HwErrc::CameraTimeout, "camera '" + pending_->config.cameraSource + "' did not answer within " +
                                             QString::number(cameraOpenTimeoutS_, 'f', 1).toStdString() + " s"};
  }
  std::unique_ptr<PendingCamera> p = std::move(pending_);
  emit connectingChanged(false, p->source);
  if (error) {
    emit cameraFailed(p->source, QString::fromStdString(error->message));
    return;
  }
  const QString description = QString::fromStdString(camera->describe());
  if (p->stageBench) {
    // The StageLink stage: the bench brings the camera (the session's config names none).
    p->config.controller = controller_;
    p->stageBench->attachCamera(std::move(camera));
    RunConfig config = p->config;
    config.cameraSource.clear();
    Status s = Ok{};
    if (stage_ == nullptr || stage_->linkLost())
      s = Status::fail(WorkbenchErrc::StageLink, "the StageLink link was lost while the camera connected");
    if (s) {
      auto created = RunSession::create(setup_, config, p->stageBench->bench());
      if (!created) s = created.error();
      if (s) {
        stageBench_ = std::move(p->stageBench);
        stage_->clearFaults();
        s = launch(std::move(created).value(), p->config, std::move(p->recording));
        if (s) recordEvent("stage", stage_->describe());
        if (s) recordEvent("camera", description.toStdString());
      }
    }
    if (!s) {
      emit message(tr("start refused: %1").arg(QString::fromStdString(s.error().message)));
      return;
    }
    emit cameraConnected(description);
    return;
  }
  if (!(p->config.controller == controller_)) {  // parameters applied while connecting
    p->config.controller = controller_;
    if (Status s = p->session->setController(controller_); !s)
      emit message(tr("controller parameters not applied: %1").arg(QString::fromStdString(s.error().message)));
  }
  Status s = p->session->attachCamera(std::move(camera));
  if (s) s = launch(std::move(p->session), p->config, std::move(p->recording));
  if (!s) {
    emit message(tr("start refused: %1").arg(QString::fromStdString(s.error().message)));
    return;
  }
  emit cameraConnected(description);
}

void RunController::cancelPending(const QString& why) {
  if (!pending_) return;
  const QString source = pending_->source;
  pending_.reset();
  emit connectingChanged(false, source);
  emit message(tr("camera %1: %2; no run started").arg(source, why));
}

void RunController::pause() {
  // Running, or just launched (the first drain has not reported Running yet).
  const bool running = progress_.state == RunState::Running || progress_.state == RunState::Idle;
  if (!session_ || !running || !session_->running()) return;
  session_->pause();
  recordEvent("pause", "operator pause");
}

void RunController::resume() {
  if (!session_ || progress_.state != RunState::Paused) return;
  if (holdRun()) {
    emit message(tr("the hold run keeps the position for jogging: Start a run, or Stop"));
    return;
  }
  session_->resume();
  recordEvent("resume", "operator resume");
}

PathPlan RunController::holdPath() {
  PathPlan p;
  p.name = "hold";
  p.points = {PathPoint{0, 0, 0, 0}, PathPoint{1, 0, 0, 0}};
  return p;
}

Status RunController::startHold(const RunConfig& base) {
  RunConfig config = base;
  config.path = holdPath();
  startingHold_ = true;
  const Status started = start(config);
  startingHold_ = false;
  if (!started) return started;
  if (!session_) return Ok{};  // a hardware camera is connecting: the hold run starts later
  session_->pause();           // applied before any jog (commands run in order at the tick boundary)
  holdRun_ = true;
  recordEvent("hold", "hold run: the loop holds the start position for jogging");
  emit message(tr("hold run started: the loop holds the position for jogging"));
  return Ok{};
}

void RunController::endHold() {
  if (!holdRun() || !session_->running()) return;
  // The hold run ends at its next tick; joined here (one control period), then drained so its
  // record is finished before anything else starts.
  session_->stop();
  session_->wait();
  drain();
}

void RunController::recordEvent(const std::string& kind, const std::string& text) {
  if (recorder_) recorder_->onEvent(kind, text);
}

bool RunController::jogReady() const {
  if (!session_ || eStopLatched() || !session_->running()) return false;
  return holdRun_ || progress_.state == RunState::Paused;
}

void RunController::stop() {
  cancelPending(tr("connection cancelled"));
  if (session_) session_->stop();
}

bool RunController::eStopLatched() const { return eStopState_->latched(); }

void RunController::eStop() {
  if (!eStopLatched()) {
    eStopState_->engage(tr("main window"));  // onEStopChanged stops the session
    return;
  }
  if (session_) session_->eStop();  // latched already: stop again (idempotent)
}

void RunController::resetEStop() { eStopState_->reset(); }

void RunController::onEStopChanged(bool latched) {
  if (latched) {
    cancelPending(tr("connection cancelled by the e-stop"));
    // A StageLink device gets the e-stop now, not at the loop's next tick (the loop follows).
    if (session_ && stageBench_ && session_->running()) stageBench_->driver().eStopNow();
    if (session_) session_->eStop();
    const QString source = eStopState_->source();
    if (recorder_)
      recorder_->onEvent("estop", source.isEmpty() ? std::string("operator e-stop")
                                                   : "operator e-stop (" + source.toStdString() + ")");
    emit eStopChanged(true);
    emit message(tr("E-STOP: drive set to zero; latched until reset"));
  } else {
    if (session_) session_->resetEStop();
    emit eStopChanged(false);
    emit message(tr("e-stop reset"));
  }
}

Status RunController::setController(const ControllerParams& params) {
  if (session_)
    if (Status s = session_->setController(params); !s) return s;
  controller_ = params;
  if (recorder_) recorder_->onEvent("parameter_change", RunRecorder::controllerJson(params).dump());
  return Ok{};
}

Status RunController::jog(Axis axis, double delta) {
  if (Status s = jogAllowed(); !s) return s;
  session_->jog(axis, delta);
  ++jogSent_;
  return Ok{};
}

Status RunController::jogTo(Axis axis, double position) {
  if (Status s = jogAllowed(); !s) return s;
  session_->jogTo(axis, position);
  ++jogSent_;
  return Ok{};
}

Status RunController::jogAllowed() const {
  if (eStopLatched())
    return Status::fail(WorkbenchErrc::EStopLatched, "the e-stop is latched: reset it before jogging");
  if (!holdRun_ && active() && progress_.state == RunState::Running)
    return Status::fail(WorkbenchErrc::RunActive, "jog is disabled while a run moves: pause it first");
  if (!jogReady())
    return Status::fail(WorkbenchErrc::NoSession, "jog needs a loop holding the stage: a paused run or a hold run");
  return Ok{};
}

void RunController::jogStop(Axis axis) {
  if (!session_) return;
  session_->jogStop(axis);
  ++jogSent_;
}

Status RunController::setJogLimits(Axis axis, const JogLimits& limits) {
  if (!session_) return Status::fail(WorkbenchErrc::NoSession, "jog limits need a session");
  if (Status s = session_->setJogLimits(axis, limits); !s) return s;
  ++jogSent_;
  return Ok{};
}

bool RunController::jogBusy() const { return session_ && (progress_.jogCommands < jogSent_ || progress_.jogging); }

void RunController::drain() {
  pollCamera();
  if (!session_) return;
  tickBuf_.clear();
  frameBuf_.clear();
  session_->ticks().drain(tickBuf_);
  session_->frames().drain(frameBuf_);
  if (recorder_) {
    for (const TickSample& t : tickBuf_) recorder_->onTick(t);
    for (const FrameSample& f : frameBuf_) recorder_->onFrame(f);
  }
  if (!tickBuf_.empty()) {
    lastDesired_ = tickBuf_.back().desired;
    emit ticksDrained(tickBuf_);
  }
  if (!frameBuf_.empty()) emit framesDrained(frameBuf_);
  if (auto live = session_->latestFrame(); live && live->sequence != liveSequence_) {
    liveSequence_ = live->sequence;
    emit liveFrame(live);
  }
  const RunProgress p = session_->progress();
  if (!(p == progress_)) {
    progress_ = p;
    emit progressChanged(progress_);
  }
  // Ended: finished, stopped or faulted (an e-stopped session keeps its control thread for jogging).
  if (!endReported_ && !isActive(p.state) && p.state != RunState::Idle) {
    endReported_ = true;
    finishRecording();
    emit runEnded(session_->summary());
  }
  emit drained();
}

}  // namespace mtp
