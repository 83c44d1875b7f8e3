#pragma once
// Run panel: profile, path (built-ins or a CSV / G-code file, with a preview and the limits check),
// protocol, vision mode and rate, latency; start / pause / resume / stop; progress and ETA; and the
// e-stop (always enabled, latched until reset). Builds the RunConfig the runtime gets. GUI thread.

#include <QWidget>
#include <optional>

#include "mtp/command/PathPlan.h"
#include "mtp/runtime/RunConfig.h"
#include "mtp/runtime/RunProgress.h"

class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QLineEdit;
class QProgressBar;
class QPushButton;
class QCustomPlot;

namespace mtp {

/// Run set-up and run control.
class RunPanel : public QWidget {
  Q_OBJECT
 public:
  explicit RunPanel(QWidget* parent = nullptr);

  /// Built-in path names offered in the list (core's builtinPathNames()).
  static QStringList builtinPaths();
  /// The plan of a built-in (core's builtinPath(): the same plan `mtp simulate --path` runs), or an error.
  static Result<PathPlan> builtinPath(const QString& name);

  /// Selects a built-in by name or loads a CSV / G-code file; updates the preview and limits check.
  /// False (and the error shown) when the name is unknown or the file does not parse.
  bool selectPath(const QString& nameOrFile);
  const PathPlan& path() const { return path_; }
  /// Result of checkPathLimits for the current path against `limits`.
  bool pathWithinLimits() const { return limitsOk_; }
  /// Travel / speed / acceleration limits the path is checked against (the profile's safety.path).
  void setLimits(const PathLimits& limits);
  const PathLimits& limits() const { return limits_; }

  /// `base` (the profile's run configuration: RunController::profileConfig(), i.e. applyProfile)
  /// with the panel's fields over it: path, protocol, vision mode and rate, latency, real-time
  /// pacing, and the limits of setLimits() as safety.path. Everything else (model Ĝ, controller,
  /// other safety limits) is the base's.
  RunConfig config(const RunConfig& base = {}) const;
  void setProfileName(const QString& name);
  /// Non-empty: a start is waiting for the camera `source` (Start disabled, Stop cancels, the
  /// state line says so); empty: back to showProgress().
  void setConnecting(const QString& source);

  /// Reflects the run's state: enables/disables buttons, progress, ETA.
  void showProgress(const RunProgress& progress);
  /// Latched e-stop display (button text, reset enabled).
  void setEStopLatched(bool latched);
  /// The last run's summary (MainWindow::runSummaryText), in full under the state line
  /// (objectName "lastRunLabel"); the status bar's room for it is cut at 1280 px.
  void setLastRun(const QString& summary);

 signals:
  void startRequested();
  void pauseRequested();
  void resumeRequested();
  void stopRequested();
  void eStopRequested();
  void resetEStopRequested();
  void loadProfileRequested();
  void pathChanged(const mtp::PathPlan& plan);

 private:
  void updatePreview();
  void browsePath();

  QLineEdit* profile_;
  QComboBox* pathCombo_;
  QLabel* pathInfo_;
  QCustomPlot* preview_;
  QComboBox* protocol_;
  QComboBox* vision_;
  QDoubleSpinBox* visionHz_;
  QDoubleSpinBox* latencyMs_;
  QPushButton* start_;
  QPushButton* pause_;
  QPushButton* stop_;
  QPushButton* eStop_;
  QPushButton* resetEStop_;
  QProgressBar* progress_;
  QLabel* eta_;
  QLabel* lastRun_;
  PathPlan path_;
  PathLimits limits_;
  bool limitsOk_ = false;
  bool latched_ = false;
  RunState state_ = RunState::Idle;
  QString connecting_;
  RunProgress last_;
};

}  // namespace mtp
