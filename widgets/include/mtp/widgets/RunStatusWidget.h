#pragma once
// Status-bar content: SIMULATION / HARDWARE badge, control rate and tick jitter, camera fps, vision
// rate f_V.B., f_T.P./f_V.B. (eq. 6.12 wants it below 1), run state and the active calibration.
// GUI thread.

#include <QWidget>

#include "mtp/runtime/RunProgress.h"

class QLabel;

namespace mtp {

/// Row of status labels fed from RunProgress snapshots.
class RunStatusWidget : public QWidget {
  Q_OBJECT
 public:
  explicit RunStatusWidget(QWidget* parent = nullptr);
  /// SIMULATION (amber) or HARDWARE (green: a real camera or stage is in use).
  void setSimulation(bool simulation);
  bool simulation() const { return simulation_; }
  /// What is simulated and what is real (the badge's tooltip).
  void setModeDetail(const QString& text);
  void setCalibration(const QString& text);
  void showProgress(const RunProgress& p);
  /// A hold run (started by a jog from idle, paused at once) reads "hold (jog)", not "paused".
  void setHoldRun(bool hold);
  /// While latched the state label reads "E-STOP LATCHED" (red) whatever the run state.
  void setEStopLatched(bool latched);
  /// Current texts (for tests and the screenshot description).
  QString text() const;

 private:
  QLabel* mode_;
  QLabel* control_;
  QLabel* camera_;
  QLabel* vision_;
  QLabel* ratio_;
  QLabel* state_;
  QLabel* calibration_;
  bool simulation_ = true;
  bool eStopLatched_ = false;
  bool holdRun_ = false;
  RunProgress last_;
};

}  // namespace mtp
