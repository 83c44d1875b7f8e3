#include "mtp/widgets/StageConnection.h"

#include <mutex>
#include <system_error>
#include <thread>

namespace mtp {

// The worker thread's answer, shared with the GUI thread only through this.
struct StageConnection::Pending {
  std::mutex mutex;
  bool done = false;
  std::unique_ptr<StageLinkDriver> driver;
  Error error;
};

StageConnection::StageConnection(QObject* parent) : QObject(parent) {
  poll_.setInterval(kPollMs);
  connect(&poll_, &QTimer::timeout, this, &StageConnection::poll);
}

StageConnection::~StageConnection() = default;

void StageConnection::connectTo(const QString& spec, const StageLinkOptions& options) {
  disconnectFrom();
  auto pending = std::make_shared<Pending>();
  try {
    // Detached: a device that takes its whole handshake timeout blocks this thread, never the GUI;
    // an answer nobody waits for any more closes with the last reference.
    std::thread([pending, s = spec.toStdString(), options] {
      auto d = StageLinkDriver::open(s, options);
      std::lock_guard<std::mutex> lock(pending->mutex);
      if (d.ok())
        pending->driver = std::move(d).value();
      else
        pending->error = d.error();
      pending->done = true;
    }).detach();
  } catch (const std::system_error& e) {
    emit failed(spec, tr("cannot start the connection thread: %1").arg(QString::fromUtf8(e.what())));
    return;
  }
  pending_ = std::move(pending);
  spec_ = spec;
  state_ = State::Connecting;
  poll_.start();
  emit stateChanged(state_);
}

void StageConnection::disconnectFrom() {
  const bool had = state_ != State::Disconnected;
  pending_.reset();
  driver_.reset();  // STOP once the last run / rig holding it lets go
  poll_.stop();
  spec_.clear();
  state_ = State::Disconnected;
  if (had) {
    emit disconnected();
    emit stateChanged(state_);
  }
}

void StageConnection::poll() {
  if (!pending_) return;
  std::unique_ptr<StageLinkDriver> driver;
  Error error;
  {
    std::lock_guard<std::mutex> lock(pending_->mutex);
    if (!pending_->done) return;
    driver = std::move(pending_->driver);
    error = pending_->error;
  }
  pending_.reset();
  poll_.stop();
  if (!driver) {
    const QString spec = spec_;
    spec_.clear();
    state_ = State::Disconnected;
    emit failed(spec, QString::fromStdString(error.message));
    emit stateChanged(state_);
    return;
  }
  driver_ = std::shared_ptr<StageLinkDriver>(std::move(driver));
  state_ = State::Connected;
  emit connected(QString::fromStdString(driver_->describe()));
  emit stateChanged(state_);
}

}  // namespace mtp
