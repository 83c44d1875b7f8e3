#pragma once
// Hardware → Stage…: choose the StageLink drive (a serial device found under /dev/ttyACM*,
// /dev/ttyUSB*, /dev/serial/by-id, or typed: serial:PATH | udp:HOST:PORT), Connect (off the GUI
// thread: StageConnection), see the device's handshake (protocol version, device id, axes,
// counts per revolution, control period, watchdog N, travel limits, voltage range) and the live
// link counters (frames, late replies, CRC errors, sequence gaps, largest run of missed replies),
// Disconnect. Non-modal; the main window stores the choice in the profile (hardware.stage).
// GUI thread.

#include <QDialog>
#include <QTimer>

class QComboBox;
class QLabel;
class QPushButton;

namespace mtp {

class StageConnection;

/// The StageLink connection dialog.
class StageDialog : public QDialog {
  Q_OBJECT
 public:
  /// Counters refresh rate, Hz.
  static constexpr int kRefreshHz = 5;
  /// `connection` (not owned) outlives the dialog.
  explicit StageDialog(StageConnection* connection, QWidget* parent = nullptr);

  /// The spec in the field ("serial:/dev/ttyACM0", "udp:HOST:PORT").
  QString specText() const;
  void setSpecText(const QString& spec);
  /// Serial devices present now, as specs.
  static QStringList serialCandidates();
  /// The handshake and counters as shown (tests, screenshots).
  QString handshakeText() const;
  QString countersText() const;
  QString statusText() const;

  /// What the Connect / Disconnect buttons do.
  void connectToSpec();
  void disconnectStage();

 signals:
  /// The operator disconnected (runs use the simulated stage from now on).
  void stageReleased();

 private:
  void showState();
  void refreshCounters();

  StageConnection* connection_;
  QComboBox* spec_ = nullptr;
  QPushButton* connect_ = nullptr;
  QPushButton* disconnect_ = nullptr;
  QLabel* status_ = nullptr;
  QLabel* handshake_ = nullptr;
  QLabel* counters_ = nullptr;
  QString lastError_;
  QTimer refresh_;
};

}  // namespace mtp
