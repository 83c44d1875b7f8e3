#pragma once
// The workbench main window (issue "workbench GUI"): plots in the centre; docks for the camera view,
// the target preview + screen chooser, the run panel, parameters and jog; the status bar with the
// SIMULATION/HARDWARE badge and rates. GUI thread only: it paints and reacts; the runtime's threads
// do the work (DESIGN.md "Threads and time"). Geometry and dock state persist through QSettings.

#include <QImage>
#include <QMainWindow>
#include <QPointer>
#include <QString>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>

#include "mtp/io/Setup.h"
#include "mtp/runtime/FrameSample.h"
#include "mtp/runtime/RunConfig.h"
#include "mtp/runtime/RunProgress.h"
#include "mtp/runtime/RunSummary.h"
#include "mtp/runtime/TickSample.h"
#include "mtp/target/TargetState.h"

namespace mtp {

class CameraPanel;
class GainCheck;
struct LiveFrame;
class ImageView;
class JogDriver;
class JogPanel;
class ParametersPanel;
class PathPlot;
class PositionReadout;
class RunFileLoader;
struct RecordedRun;
class RunController;
class RunPanel;
class RunStatusWidget;
class ScreenChooser;
class StageConnection;
class StageDialog;
class TargetWindow;
class TargetWindowSink;
class TimePlot;

/// Top-level window of mtp-workbench.
class MainWindow : public QMainWindow {
  Q_OBJECT
 public:
  /// Plots are replotted after every drain of the run (RunController::kDrainHz), when new samples came.
  static constexpr int kPlotHz = 60;
  /// Plot history kept, s.
  static constexpr double kPlotWindowS = 60.0;

  explicit MainWindow(QWidget* parent = nullptr);
  ~MainWindow() override;

  /// Loads a profile (schema migration + validation); false and a message box-free error in
  /// `error` when it is refused (the previous profile stays active).
  bool loadProfile(const QString& file, QString* error = nullptr);
  const Setup& setup() const;
  /// File of the profile in use ("" = the built-in default).
  const QString& profilePath() const { return profilePath_; }
  /// Loads the profile used last (QSettings "profile/path", written by every successful
  /// loadProfile()); false with `error` when it is gone or refused (the built-in one stays), false
  /// without an error when none was remembered.
  bool restoreLastProfile(QString* error = nullptr);
  /// File → Save profile: the profile in use with the current controller gains (Parameters) into
  /// `file`, which becomes the profile in use. Error WorkbenchErrc::ProfileSave naming the file and the key.
  Status saveProfileAs(const QString& file);
  /// Opens the calibration wizard `kind` on the simulation and the profile in use (Accept saves
  /// into the profile's file, or asks where when it is the built-in one, and reloads it).
  class CalibrationWizard* openCalibration(const std::string& kind);
  /// Calibration → ISO 230-2 positioning test…: the test dialog (non-modal) on this window's run
  /// controller, with the run panel's loop settings; its runs show in the plots. Null (and a
  /// message) while another run is active.
  class Iso2302Dialog* openIso2302Test();
  /// Calibration → Restore previous: undoes the active calibration of `kind` in the profile's file
  /// (ProfileCalibration restorePreviousCalibration: its previous values back, the record it
  /// replaced active again) and reloads it; returns the withdrawn record's id.
  Result<QString> restoreCalibration(const std::string& kind);
  /// Starts a run: the profile's run configuration (RunController::profileConfig) with the run
  /// panel's fields and the parameters over it; false + `error` when refused. With a hardware camera
  /// true means "connecting": the camera opens off the GUI thread and the run starts when it
  /// answers, or falls back to the simulation with a message (onCameraFailed).
  bool startRun(QString* error = nullptr);

  /// Parameters → Apply: shows the loop margins (GainCheck) and, when the change destabilises a loop
  /// or more than doubles a gain, asks first (a message box, or the hook below); true = applied.
  bool applyGains(const ControllerParams& params);
  /// Replaces the confirmation box (tests): returns true to apply.
  void setGainConfirmation(std::function<bool(const GainCheck&)> confirm) { confirmGains_ = std::move(confirm); }

  RunController* controller() const { return controller_; }
  RunPanel* runPanel() const { return runPanel_; }
  ParametersPanel* parametersPanel() const { return parameters_; }
  JogPanel* jogPanel() const { return jog_; }
  JogDriver* jogDriver() const { return jogDriver_; }
  /// Starts a hold run for jogging from idle (the run panel's loop settings, the hold path).
  Status startHoldRun();
  PathPlot* pathPlot() const { return pathPlot_; }
  /// The digital position readout (Position dock).
  PositionReadout* positionReadout() const { return readout_; }
  TimePlot* velocityPlot() const { return velocityPlot_; }
  TimePlot* predictorPlot() const { return predictorPlot_; }
  TimePlot* voltagePlot() const { return voltagePlot_; }
  CameraPanel* cameraPanel() const { return camera_; }
  TargetWindow* targetWindow() const { return targetWindow_; }
  ScreenChooser* screenChooser() const { return screens_; }
  RunStatusWidget* statusWidget() const { return status_; }
  TargetWindowSink* targetSink() const { return targetSink_; }
  /// Hardware camera source in use ("" = the synthetic camera): from the profile's "hardware"
  /// section or Hardware → Camera…. A run falls back to simulation (and says so) when it is missing.
  const QString& cameraSource() const { return cameraSource_; }
  /// Selects the camera source ("" = simulation) and updates the SIMULATION / HARDWARE badge.
  void setCameraSource(const QString& source, double exposureS = 0.0);
  /// Opens the Hardware → Camera… dialog (non-modal; returns it).
  class CameraDialog* openCameraDialog();
  /// The StageLink stage connection (Hardware → Stage…, or the profile's hardware.stage): while
  /// connected, runs, hold runs (jog) and calibration wizards go through it.
  StageConnection* stageConnection() const { return stage_; }
  /// Opens the Hardware → Stage… dialog (non-modal; returns it). Its Connect stores the spec in the
  /// profile's hardware.stage (saved into the profile's file when there is one); its Disconnect
  /// clears it.
  StageDialog* openStageDialog();
  /// File → Open run: reads `file` off the GUI thread (RunFileLoader) and shows it in the plots
  /// (showRecordedRun); a run file that cannot be read is reported in a message box.
  void openRun(const QString& file);
  /// The recorded run in the four plots (its whole duration; the next run clears it).
  void showRecordedRun(const RecordedRun& run);
  RunFileLoader* runLoader() const { return runLoader_; }
  /// File shown by File → Open run ("" = the live run).
  const QString& reviewedRun() const { return reviewedRun_; }
  /// Help → Keyboard shortcuts: every key of the workbench, one per line.
  static QString keyboardShortcutsText();
  /// Help → About: name, version, git commit, Qt version.
  static QString aboutText();
  /// One line for a finished run: state, max / rms deviation (µm), duration (s), faults.
  static QString runSummaryText(const RunSummary& summary);
  /// Summary of the last finished run (empty before the first).
  const std::optional<RunSummary>& lastSummary() const { return lastSummary_; }
  /// Refreshes requested (one per drain).
  long long refreshCount() const { return refreshCount_; }
  /// Paint events of the velocity plot (what reached the screen; ≥ 30/s during a run is the target).
  long long replotCount() const { return replotCount_; }
  /// Velocity-plot paint events per wall-clock second while the last run was active.
  double runRepaintRateHz() const;
  /// Plot refreshes (drains) per wall-clock second while the last run was active.
  double runRefreshRateHz() const;
  /// RMS of the plotted true predictor error ē (eq. 6.16–6.18), planar, µm (0 before a run).
  double plottedPredictorErrorRmsUm() const;
  /// Frames of the run's vision thread shown in the camera dock.
  long long monitorFrames() const;

 protected:
  void closeEvent(QCloseEvent* event) override;
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  void buildDocks();
  /// Initial / restored size bounded by the screen's available area (fits 1280 × 800).
  void fitToScreen();
  void buildMenus();
  void onTicks(const std::vector<TickSample>& ticks);
  void onFrames(const std::vector<FrameSample>& frames);
  void onProgress(const RunProgress& progress);
  void onRunEnded(const RunSummary& summary);
  void refreshPlots();
  /// Rasterizes and shows `placement` on the GUI thread (idle target; runs go through the sink).
  void showTarget(const TargetPlacement& placement);
  void applyTarget(const TargetPlacement& placement, const QImage& image);
  void applySetup();
  void chooseProfile();
  void exportAllPlots();
  void onLiveFrame(const std::shared_ptr<const LiveFrame>& frame);
  void onTargetShown(const TargetState& state, const QImage& image);
  /// Stage position (stage axes, µm relative to the start) of a target-relative measurement x̄
  /// taken with `target` shown: x = (x_target − x_offset) − x̄ (eq. 6.1, 6.3); θ as measured.
  Pose2 stagePositionOf(const TargetPlacement& target, const Pose2& relative) const;
  void updateModeBadge();
  /// The profile's hardware.stage: connect to it (off the GUI thread), or disconnect for "".
  void applyStageChoice(const QString& spec);
  /// Stores `spec` as the profile's hardware.stage (and into its file when there is one).
  void storeStageChoice(const QString& spec);
  /// Why a run cannot start now on the stage (connecting, a wizard holds it), else Ok.
  Status stageBusy() const;
  void onCameraFailed(const QString& source, const QString& reason);
  void showVisionMessage();
  /// The application's e-stop latch changed: run panel, status bar, window title, jog.
  void showEStop(bool latched);
  /// Plots, readout and ē cleared for a new run with `config`.
  void beginRunView(const RunConfig& config);
  /// Jog is enabled unless the e-stop is latched, a camera connects or a run moves its path.
  void updateJogEnabled();

  RunController* controller_ = nullptr;
  RunPanel* runPanel_ = nullptr;
  ParametersPanel* parameters_ = nullptr;
  JogPanel* jog_ = nullptr;
  JogDriver* jogDriver_ = nullptr;
  RunFileLoader* runLoader_ = nullptr;
  QString reviewedRun_;
  PositionReadout* readout_ = nullptr;
  PathPlot* pathPlot_ = nullptr;
  TimePlot* velocityPlot_ = nullptr;
  TimePlot* predictorPlot_ = nullptr;
  int trueErrorView_ = 0, correctionView_ = 1;  ///< predictorPlot_'s views
  TimePlot* voltagePlot_ = nullptr;
  CameraPanel* camera_ = nullptr;
  ImageView* targetPreview_ = nullptr;
  ScreenChooser* screens_ = nullptr;
  TargetWindow* targetWindow_ = nullptr;
  RunStatusWidget* status_ = nullptr;
  TargetWindowSink* targetSink_ = nullptr;
  std::function<bool(const GainCheck&)> confirmGains_;
  QString cameraSource_;
  StageConnection* stage_ = nullptr;
  QPointer<class CalibrationWizard> stageWizard_;  ///< the open wizard on the StageLink stage
  double cameraExposureS_ = 0;
  bool settingsRestored_ = false;  ///< a saved geometry was restored
  bool runOnHardware_ = false;     ///< the current / last run captured from cameraSource_
  bool cameraConnecting_ = false;  ///< a start waits for cameraSource_
  RunConfig fallbackConfig_;       ///< the simulated config of a hardware start (used when the camera fails)

  QString profileName_;
  QString profilePath_;  ///< file of the loaded profile ("" = built-in default); calibrations save into it
  std::int64_t runStartNs_ = 0;
  bool haveRunStart_ = false;
  std::int64_t lastPlotNs_ = 0;
  TickSample lastPlotted_;
  bool haveLastPlotted_ = false;
  std::optional<TargetPlacement> shownTarget_;
  std::optional<Eigen::Vector2d> firstTargetUm_;
  Pose2 lastEncoder_;  ///< encoders of the newest drained tick (the readout's still test)
  std::optional<RunSummary> lastSummary_;
  long long refreshCount_ = 0;
  long long replotCount_ = 0;
  long long activeReplots_ = 0;
  long long activeRefreshes_ = 0;
  double activeWallS_ = 0;
  std::int64_t lastRefreshWallNs_ = 0;
  double eSum2_ = 0;
  long long eCount_ = 0;
  TargetLayout displayLayout_;      ///< layout as drawn (offset code on for the digital-code protocol)
  RunConfig runConfig_;             ///< configuration of the current / last run
  TargetPlacement startPlacement_;  ///< target at the start of the run (under the principal point)
};

}  // namespace mtp
