#pragma once
// Calibration → ISO 230-2 positioning test…: the bidirectional positioning test of one axis
// (runtime/Iso2302Procedure, the procedure `mtp iso230` runs) on the bench the workbench drives.
// The operator sets the axis, the targets, the repeats, the approach (traverse speed and the overrun
// beyond the end targets that makes every approach come from one side) and the dwell; Start runs the
// cycle as one recorded run of the RunController (its loop thread; this dialog only follows the
// drained ticks, kDrainHz), so the main window's plots show it and the GUI thread never waits on
// the stage. Progress: stop k of N, target i of m, cycle j of n. Stop test stops the run (drive to
// zero, the stage brakes; the record closes as stopped). The application's e-stop (EStopState, F1,
// the banner here) refuses Start while latched and ends a test at once. At the end the run file
// (kind "iso230_2", the deviations and results in its parameters) gets its report: Export report…
// (PDF / HTML, ReportRenderer) or Open report (HTML beside the run file, in the desktop's viewer).
// GUI thread.

#include <QDialog>
#include <QPointer>
#include <functional>
#include <optional>

#include "mtp/base/Result.h"
#include "mtp/runtime/Iso2302Procedure.h"
#include "mtp/runtime/RunConfig.h"
#include "mtp/widgets/RunController.h"

class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QLineEdit;
class QProgressBar;
class QPushButton;
class QSpinBox;

namespace mtp {

class RunRecorder;
struct RunSummary;
struct TickSample;

/// The ISO 230-2 positioning test dialog (see the file comment).
class Iso2302Dialog : public QDialog {
  Q_OBJECT
 public:
  /// `controller` (not owned) runs the test; `baseConfig` gives the run's loop settings at Start
  /// (the main window: the run panel's over the profile's).
  Iso2302Dialog(RunController* controller, std::function<RunConfig()> baseConfig, QWidget* parent = nullptr);
  ~Iso2302Dialog() override;

  /// The plan the fields describe; error "iso230_input" naming the field (targets not numbers).
  Result<Iso2302Plan> plan() const;
  /// Sets the fields (tests, a remembered plan).
  void setPlan(const Iso2302Plan& plan);
  /// Start: builds the procedure on baseConfig() and starts its run; error (nothing started) when
  /// the plan or the run is refused (e-stop latched, a run active, limits).
  Status startTest();
  /// Stop test: the run stops (drive zero); the record closes as stopped.
  void stopTest();
  /// A test is running.
  bool running() const { return running_; }
  /// Progress of the running / last test (zero before the first).
  Iso2302Progress progress() const;
  /// Outcome of the last finished test.
  const std::optional<Iso2302Outcome>& outcome() const { return outcome_; }
  /// Run file of the last test ("" before the first).
  const QString& runFile() const { return runFile_; }
  /// Writes the last test's report to `path` (.pdf or .html). Errors: no test yet, the format, the
  /// renderer's.
  Status exportReport(const QString& path) const;
  /// The progress line ("stop 3 of 12 — target 2 of 2 (500 µm) ↑, cycle 1 of 2").
  QString progressText() const;
  /// The result line (A, E, R, B with U, or why there is none).
  QString resultText() const;

 signals:
  /// A test's run is about to start with `config` (the main window resets its plots for it).
  void testStarting(const mtp::RunConfig& config);
  /// A test ended (ok or not: outcome()).
  void testFinished();

 protected:
  void reject() override;

 private:
  void onTicks(const std::vector<TickSample>& ticks);
  void onEnded();
  void recordOutcome(RunRecorder& recorder, const RunSummary& summary);
  void updateButtons();
  void showProgress();

  QPointer<RunController> controller_;  ///< may go first when the main window closes
  std::function<RunConfig()> baseConfig_;
  std::optional<Iso2302Procedure> procedure_;
  std::optional<Iso2302Outcome> outcome_;
  bool running_ = false;
  QString runFile_;
  QComboBox* axis_;
  QLineEdit* targets_;
  QSpinBox* repeats_;
  QDoubleSpinBox* speed_;
  QDoubleSpinBox* overrun_;
  QDoubleSpinBox* dwell_;
  QDoubleSpinBox* scaleU_;
  QDoubleSpinBox* deviceU_;
  QLabel* duration_;
  QProgressBar* bar_;
  QLabel* progressLabel_;
  QLabel* result_;
  QPushButton* start_;
  QPushButton* stop_;
  QPushButton* export_;
  QPushButton* open_;
};

}  // namespace mtp
