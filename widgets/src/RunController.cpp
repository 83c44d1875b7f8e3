#include "mtp/widgets/RunController.h"

namespace mtp {

namespace {
bool isActive(RunState s) { return s == RunState::Running || s == RunState::Paused; }
}  // namespace

RunController::RunController(const Setup& setup, QObject* parent) : QObject(parent), setup_(setup) {
  drainTimer_.setInterval(1000 / kDrainHz);
  connect(&drainTimer_, &QTimer::timeout, this, &RunController::drain);
  drainTimer_.start();
  tickBuf_.reserve(4096);
  frameBuf_.reserve(256);
}

// The session's destructor requests its threads to stop and joins them (a stopped or e-stopped
// session may keep its control thread alive for jogging, so wait() is not used here).
RunController::~RunController() { session_.reset(); }

void RunController::setSetup(const Setup& setup) { setup_ = setup; }

bool RunController::active() const { return session_ && isActive(progress_.state); }

Status RunController::start(const RunConfig& configIn) {
  if (eStopLatched_) return Status::fail("e_stop_latched", "the e-stop is latched: reset it before starting");
  if (active()) return Status::fail("run_active", "a run is already active");
  if (session_) {
    drain();
    session_.reset();
  }
  RunConfig config = configIn;
  config.controller = controller_;
  auto created = RunSession::create(setup_, config);
  if (!created) return created.error();
  session_ = std::move(created.value());
  const Status started = session_->start();
  if (!started) {
    session_.reset();
    return started;
  }
  endReported_ = false;
  progress_ = session_->progress();
  emit progressChanged(progress_);
  emit message(tr("run started: %1").arg(QString::fromStdString(config.path.name)));
  return Ok{};
}

void RunController::pause() {
  if (session_) session_->pause();
}

void RunController::resume() {
  if (session_) session_->resume();
}

void RunController::stop() {
  if (session_) session_->stop();
}

void RunController::eStop() {
  if (session_) session_->eStop();
  if (!eStopLatched_) {
    eStopLatched_ = true;
    emit eStopChanged(true);
    emit message(tr("E-STOP: drive set to zero; latched until reset"));
  }
}

void RunController::resetEStop() {
  if (session_) session_->resetEStop();
  if (eStopLatched_) {
    eStopLatched_ = false;
    emit eStopChanged(false);
    emit message(tr("e-stop reset"));
  }
}

void RunController::setController(const ControllerParams& params) {
  controller_ = params;
  if (session_) session_->setController(params);
}

Status RunController::jog(Axis axis, double delta) {
  if (active() && progress_.state == RunState::Running)
    return Status::fail("run_active", "jog is disabled during a run");
  if (!session_) return Status::fail("no_session", "jog needs a session: start a run (and pause it) first");
  session_->jog(axis, delta);
  return Ok{};
}

void RunController::drain() {
  if (!session_) return;
  tickBuf_.clear();
  frameBuf_.clear();
  session_->ticks().drain(tickBuf_);
  session_->frames().drain(frameBuf_);
  if (!tickBuf_.empty()) emit ticksDrained(tickBuf_);
  if (!frameBuf_.empty()) emit framesDrained(frameBuf_);
  const RunProgress p = session_->progress();
  if (!(p == progress_)) {
    progress_ = p;
    emit progressChanged(progress_);
  }
  // Ended: finished, stopped or faulted (an e-stopped session keeps its control thread for jogging).
  if (!endReported_ && !isActive(p.state) && p.state != RunState::Idle) {
    endReported_ = true;
    emit runEnded(session_->summary());
  }
}

}  // namespace mtp
