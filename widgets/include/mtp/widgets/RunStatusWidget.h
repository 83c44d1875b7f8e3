#pragma once
// Status-bar content: a SIMULATION / HARDWARE badge for the camera and one for the stage, control rate and tick jitter,
// camera fps, vision rate f_V.B., f_T.P./f_V.B. (eq. 6.12 wants it below 1), run state and the active calibration. GUI
// thread.

#include <QWidget>

#include "mtp/runtime/RunProgress.h"

class QLabel;

namespace mtp {

/// Row of status labels fed from RunProgress snapshots.
class RunStatusWidget : public QWidget {
  Q_OBJECT
 public:
  explicit RunStatusWidget(QWidget* parent = nullptr);
  /// The camera's badge: "CAMERA SIMULATION" (amber) or "CAMERA HARDWARE" (green); `detail` its tooltip.
  void setCameraMode(bool hardware, const QString& detail = {});
  /// The stage's badge: "STAGE SIMULATION" (amber) or "STAGE HARDWARE" (green); `detail` its tooltip.
  void setStageMode(bool hardware, const QString& detail = {});
  bool cameraHardware() const { return cameraHardware_; }
  bool stageHardware() const { return stageHardware_; }
  /// True when neither the camera nor the stage is hardware.
  bool simulation() const { return !cameraHardware_ && !stageHardware_; }
  void setCalibration(const QString& text);
  void showProgress(const RunProgress& p);
  /// A hold run (started by a jog from idle, paused at once) reads "hold (jog)", not "paused".
  void setHoldRun(bool hold);
  /// While latched the state label reads "E-STOP LATCHED" (red) whatever the run state.
  void setEStopLatched(bool latched);
  /// Current texts (for tests and the screenshot description).
  QString text() const;

 private:
  QLabel* mode_;       // the camera's badge ("modeBadge")
  QLabel* stageMode_;  // the stage's ("stageBadge")
  QLabel* control_;
  QLabel* camera_;
  QLabel* vision_;
  QLabel* ratio_;
  QLabel* state_;
  QLabel* calibration_;
  bool cameraHardware_ = false;
  bool stageHardware_ = false;
  bool eStopLatched_ = false;
  bool holdRun_ = false;
  RunProgress last_;
};

}  // namespace mtp
