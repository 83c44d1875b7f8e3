#pragma once
// The workbench's StageLink drive (Hardware → Stage…): one connection shared by runs, jogs (hold
// runs) and calibration wizards, each building its bench over it (runtime/StageLinkBench,
// calib/StageLinkRig). connectTo(spec) opens the device on a worker thread (StageLinkDriver::open:
// transport, handshake) and returns at once; a poll timer on the GUI thread picks the outcome up
// and emits connected() or failed(); the GUI never waits for the device. A late answer after
// disconnectFrom() or a newer connectTo() is closed on that thread. Disconnect drops the driver
// (STOP to the device) once no run or rig holds it any more (shared ownership).
// Lives on the GUI thread; driver() may be handed to any thread.

#include <QObject>
#include <QString>
#include <QTimer>
#include <memory>

#include "mtp/hw/StageLinkDriver.h"

namespace mtp {

/// Asynchronous open / close of the workbench's StageLink drive.
class StageConnection : public QObject {
  Q_OBJECT
 public:
  enum class State { Disconnected, Connecting, Connected };
  /// How often the GUI thread looks for the worker's answer, ms.
  static constexpr int kPollMs = 20;

  explicit StageConnection(QObject* parent = nullptr);
  ~StageConnection() override;

  /// Opens `spec` ("serial:/dev/ttyACM0" | "udp:HOST:PORT") off the GUI thread, replacing any
  /// connection. Returns at once; connected() or failed() follows.
  void connectTo(const QString& spec, const StageLinkOptions& options = {});
  /// Closes the connection (or forgets a pending one); emits disconnected() when there was one.
  void disconnectFrom();

  State state() const { return state_; }
  bool isConnected() const { return state_ == State::Connected; }
  /// The spec connected to, or being connected to ("" when disconnected).
  const QString& spec() const { return spec_; }
  /// The connected driver (null unless connected).
  std::shared_ptr<StageLinkDriver> driver() const { return driver_; }

 signals:
  void connected(const QString& description);
  void failed(const QString& spec, const QString& reason);
  void disconnected();
  /// The connection's state changed (any of the above).
  void stateChanged(mtp::StageConnection::State state);

 private:
  struct Pending;
  void poll();

  State state_ = State::Disconnected;
  QString spec_;
  std::shared_ptr<Pending> pending_;
  std::shared_ptr<StageLinkDriver> driver_;
  QTimer poll_;
};

}  // namespace mtp
