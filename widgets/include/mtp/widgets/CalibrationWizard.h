#pragma once
// The calibration wizard frame shared by every calibration (QWizard): Preflight → Measure →
// Results. The side panel shows each step's state (to do / running / done / failed). Preflight
// runs the procedure's checks (target visible, travel free, e-stop reset) before any motion; Next
// is only enabled when they pass. Measure runs the procedure off the GUI thread with a progress
// bar; Cancel (or Back, or closing) stops it and the stage (drive 0). Results shows mean ± σ lines
// and the procedure's plots (QCustomPlot); Accept writes the result into the profile (date, id,
// figures; previous calibration restorable) and Retry measures again. Leaving a page and coming
// back restarts that step cleanly. Every measurement (session) is recorded into a run file in the
// run folder (default: the app data folder's runs/, as GUI runs), finished, failed or cancelled
// (CalibrationRunFile, as `mtp calibrate --run-file`); the results page says where.
// Open it from the main window: `auto* w = new MagnificationWizard(rig, profileDoc, profilePath,
// this); w->setAttribute(Qt::WA_DeleteOnClose); w->show();` (or CalibrationWizard::simulated(...)
// for the built-in simulation, CalibrationWizard::onStage(...) for a connected StageLink drive) and
// connect calibrationAccepted to reload the profile.
// E-stop: the wizard follows the application's EStopState (one latch for every window): its rig's
// latch is engaged and reset with it (the preflight's "e-stop reset" check reads it and a running
// measurement is cancelled, drive 0), Next is refused while it is latched, and the side panel
// carries the E-STOP (F1) / Reset buttons and the latched indicator (EStopBanner).
// Operator and environment: the results page asks for the operator, the ambient temperature and
// notes; Export report… writes the session's calibration report (PDF/HTML, ReportRenderer) with
// them, and the next measurement's run file stores them ("conditions").

#include <QString>
#include <QWizard>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "mtp/base/Result.h"
#include "mtp/calib/CalibrationFactory.h"
#include "mtp/calib/CalibrationResults.h"
#include "mtp/calib/CalibrationRig.h"
#include "mtp/calib/SimulatedRig.h"
#include "mtp/calib/StageLinkRig.h"
#include "mtp/io/ProfileCalibration.h"

class QDoubleSpinBox;
class QLabel;
class QLineEdit;
class QListWidget;
class QProgressBar;
class QTabWidget;
class QPlainTextEdit;

namespace mtp {

class CalibrationWorker;
class EStopBanner;
class EStopState;

/// State of one wizard step, as the side panel shows it.
enum class CalibrationStepState { ToDo, Running, Done, Failed };

/// The shared calibration wizard (see the file comment).
class CalibrationWizard : public QWizard {
  Q_OBJECT
 public:
  enum Page { PreflightPage = 0, MeasurePage = 1, ResultsPage = 2 };

  /// `rig` (not owned) must outlive the wizard and is used only by its worker thread while a job
  /// runs. `profile` is the document Accept extends; `profilePath` ("" = none) is where it is saved.
  /// The e-stop followed is EStopState::application().
  CalibrationWizard(std::string kind, CalibrationRig& rig, nlohmann::json profile, QString profilePath = {},
                    CalibrationSettings settings = {}, QWidget* parent = nullptr);
  /// A wizard on the built-in simulation (it owns the simulated bench).
  static CalibrationWizard* simulated(std::string kind, const Setup& setup, const SimulationTruth& truth = {},
                                      QString profilePath = {}, CalibrationSettings settings = {},
                                      QWidget* parent = nullptr);
  /// A wizard on a connected StageLink drive (it owns a calib/StageLinkRig over it: the device's
  /// stage and clock, the synthetic camera on its encoders); opening it acknowledges the faults the
  /// device latched. The driver must not be driven by anything else while the wizard is open.
  static CalibrationWizard* onStage(std::string kind, std::shared_ptr<StageLinkDriver> driver, const Setup& setup,
                                    QString profilePath = {}, CalibrationSettings settings = {},
                                    QWidget* parent = nullptr);
  ~CalibrationWizard() override;

  const std::string& kind() const { return kind_; }
  CalibrationStepState stepState(Page page) const { return states_[page]; }
  /// The profile document (with the accepted calibration after Accept).
  const nlohmann::json& profileDocument() const { return profile_; }
  /// Where Accept saves the profile ("" = not yet: Accept asks, see setSaveAsChooser()).
  const QString& profilePath() const { return profilePath_; }
  /// Accept with no profile file (the built-in profile) asks where to save the calibrated profile:
  /// a file dialog, or this hook (tests); "" = cancelled, nothing accepted, the wizard stays open.
  void setSaveAsChooser(std::function<QString()> chooser) { saveAs_ = std::move(chooser); }
  /// The record written by Accept.
  const std::optional<CalibrationRecord>& acceptedRecord() const { return accepted_; }
  /// The last finished report (valid on the results page).
  const std::optional<CalibrationReport>& report() const { return report_; }
  CalibrationRig& rig() { return rig_; }
  /// The simulated bench when made by simulated(), else nullptr.
  SimulatedRig* simulation() { return ownedSim_.get(); }
  /// The StageLink rig when made by onStage(), else nullptr.
  StageLinkRig* stageRig() { return ownedStage_.get(); }
  /// True while the preflight or the measurement runs on the worker thread.
  bool busy() const;
  /// Blocks until the running job has finished and its result is shown (tests).
  void waitIdle();
  /// Stops a running measurement (what the Cancel button does before closing).
  void cancelMeasurement();
  /// Folder the sessions are recorded in (created when needed); default
  /// QStandardPaths::AppDataLocation + "/runs". Takes effect at the next measurement.
  void setRunDirectory(const QString& dir) { runDir_ = dir; }
  const QString& runDirectory() const { return runDir_; }
  /// Run file of the last finished measurement ("" before any).
  QString lastRunFile() const;
  /// Operator and environment as entered on the results page.
  CalibrationConditions conditions() const;
  void setConditions(const CalibrationConditions& c);
  /// Writes the last session's report to `path` (.pdf or .html) with conditions(); what Export
  /// report… does after asking for the file. Errors from ReportRenderer::exportRun, or
  /// WorkbenchErrc::NoSession before any measurement was recorded.
  Status exportReport(const QString& path) const;
  /// The application's latch this wizard follows, and its indicator.
  EStopState* eStopState() const { return eStop_; }
  EStopBanner* eStopBanner() const { return banner_; }

 signals:
  /// Accept wrote calibration `id` (and saved the profile when a path was given).
  void calibrationAccepted(const QString& id);

 protected:
  void initializePage(int id) override;
  void cleanupPage(int id) override;
  bool validateCurrentPage() override;
  void reject() override;
  void done(int result) override;

 private:
  void setState(Page page, CalibrationStepState s);
  void startPreflight();
  void onPreflightDone();
  void startMeasurement();
  void onRunDone(bool ok);
  void showResults();
  void retry();
  bool acceptResult();
  /// "Recorded in FILE." (or why not) for the last finished measurement.
  QString recordedText() const;
  /// The application's latch changed: the rig's follows; a measurement stops; the preflight reruns.
  void onEStopChanged(bool latched);

  std::string kind_;
  CalibrationRig& rig_;
  std::unique_ptr<SimulatedRig> ownedSim_;
  std::unique_ptr<StageLinkRig> ownedStage_;
  nlohmann::json profile_;
  QString profilePath_;
  std::function<QString()> saveAs_;
  QString runDir_;
  CalibrationSettings settings_;
  std::unique_ptr<CalibrationProcedure> procedure_;
  CalibrationWorker* worker_ = nullptr;
  EStopState* eStop_ = nullptr;
  EStopBanner* banner_ = nullptr;
  CalibrationStepState states_[3] = {CalibrationStepState::ToDo, CalibrationStepState::ToDo,
                                     CalibrationStepState::ToDo};
  bool preflightOk_ = false;
  bool measured_ = false;
  bool closing_ = false;
  std::optional<CalibrationReport> report_;
  std::optional<CalibrationRecord> accepted_;

  QListWidget* steps_ = nullptr;
  QListWidget* checks_ = nullptr;
  QLabel* preflightStatus_ = nullptr;
  QProgressBar* progress_ = nullptr;
  QLabel* phase_ = nullptr;
  QLabel* measureStatus_ = nullptr;
  QPlainTextEdit* summary_ = nullptr;
  QTabWidget* plots_ = nullptr;
  QLabel* resultStatus_ = nullptr;
  QLineEdit* operator_ = nullptr;
  QDoubleSpinBox* temperature_ = nullptr;
  QLineEdit* notes_ = nullptr;

  friend class CalibrationWizardPage;
};

/// Camera & target check (exposure, contrast eq. 4.8, focus).
class CameraTargetWizard : public CalibrationWizard {
  Q_OBJECT
 public:
  CameraTargetWizard(CalibrationRig& rig, nlohmann::json profile, QString profilePath = {}, QWidget* parent = nullptr)
      : CalibrationWizard("camera_target", rig, std::move(profile), std::move(profilePath), {}, parent) {}
};
/// Optical magnification (reference dots, eq. 4.36, stepped cross-check).
class MagnificationWizard : public CalibrationWizard {
  Q_OBJECT
 public:
  MagnificationWizard(CalibrationRig& rig, nlohmann::json profile, QString profilePath = {}, QWidget* parent = nullptr)
      : CalibrationWizard("magnification", rig, std::move(profile), std::move(profilePath), {}, parent) {}
};
/// Friction threshold (breakaway voltage per axis and direction).
class FrictionWizard : public CalibrationWizard {
  Q_OBJECT
 public:
  FrictionWizard(CalibrationRig& rig, nlohmann::json profile, QString profilePath = {}, QWidget* parent = nullptr)
      : CalibrationWizard("friction", rig, std::move(profile), std::move(profilePath), {}, parent) {}
};
/// System identification (chirp, ARX, Bode with margins).
class SysidWizard : public CalibrationWizard {
  Q_OBJECT
 public:
  SysidWizard(CalibrationRig& rig, nlohmann::json profile, QString profilePath = {}, QWidget* parent = nullptr)
      : CalibrationWizard("sysid", rig, std::move(profile), std::move(profilePath), {}, parent) {}
};
/// Principal point / coaxial check (Fig 4.2).
class CoaxialWizard : public CalibrationWizard {
  Q_OBJECT
 public:
  CoaxialWizard(CalibrationRig& rig, nlohmann::json profile, QString profilePath = {}, QWidget* parent = nullptr)
      : CalibrationWizard("coaxial", rig, std::move(profile), std::move(profilePath), {}, parent) {}
};

}  // namespace mtp
