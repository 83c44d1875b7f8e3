#pragma once
// The application's one emergency-stop latch. Every window and every procedure that moves the stage
// is connected to the same EStopState: the run controller (runs and jog refuse to start and a run
// is e-stopped), every calibration wizard (its CalibrationRig's latch follows this one, so the
// preflight fails and a measurement stops), and every window shows it (EStopBanner, the run panel,
// the status bar). engage() latches until reset(); both are idempotent. application() is the
// instance the workbench uses: a child of the QCoreApplication, created on first use with the F1
// key (EStopShortcut) installed application-wide. GUI thread.

#include <QObject>
#include <QString>

namespace mtp {

/// One e-stop latch shared by every window of the application (see the file comment).
class EStopState : public QObject {
  Q_OBJECT
 public:
  explicit EStopState(QObject* parent = nullptr);

  /// The application-wide latch (created on first use; needs a QCoreApplication).
  static EStopState* application();

  bool latched() const { return latched_; }
  /// Who engaged the latch last ("run panel", "F1", "wizard friction", …); "" when not latched.
  const QString& source() const { return source_; }

 public slots:
  /// Latches the e-stop (no-op when already latched).
  void engage(const QString& source = QString());
  /// Clears the latch (no-op when not latched).
  void reset();

 signals:
  /// The latch changed (true = latched).
  void changed(bool latched);

 private:
  bool latched_ = false;
  QString source_;
};

}  // namespace mtp
