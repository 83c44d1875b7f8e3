#pragma once
// GUI-side owner of one RunSession (core/runtime). The session's own threads run the 1 kHz control
// loop and the vision role; this object only forwards commands (all non-blocking, applied by the
// runtime at its next tick boundary) and drains the session's SPSC queues kDrainHz times a second
// on the GUI thread (a precise QTimer: the GUI's pace, never the loop's), handing the samples to the
// widgets as signals, then emits drained() — the main window replots on it, so every replot has
// fresh data. The session's latest camera frame (published ≤ kLiveFrameHz by its vision thread) is
// handed on as liveFrame when it changed. Lives on the GUI thread.
//
// Every run starts from the profile: setSetup() reads the profile's run sections with applyProfile
// (the CLI's code path: calibrated model Ĝ, friction threshold, controller gains, safety limits)
// into profileConfig(), whose controller becomes the parameters the runs use until setController().
// Callers build their RunConfig on profileConfig() (RunPanel::config(base)).
//
// A hardware camera (RunConfig::cameraSource) is never opened on the GUI thread: start() validates
// the run, opens the camera on a worker thread and returns at once (connecting()); the drain timer
// polls it, and the run starts when the camera answers, or cameraFailed() says why it did not
// (within cameraOpenTimeoutS() + kCameraGraceS at the latest; nothing is started then).
//
// The e-stop is the application's EStopState (one latch for every window): eStop() engages it, and
// whoever engages it (a wizard, F1 in any window) e-stops the session here; while it is latched
// start() and jog() refuse.
//
// A StageLink stage (setStage(): the workbench's connected drive, StageConnection): every run —
// hold runs for jogging included — then runs on the device's clock (Pacing::Device) with render
// vision, its bench built by runtime/StageLinkBench over that drive (the synthetic camera renders
// where the device's encoders put the stage); starting acknowledges the faults the device latched
// (StageLinkDriver::clearFaults). A hardware camera together with it is refused for now.
//
// Jog needs a loop that holds the stage: a paused run, or — when nothing runs — a hold run
// (startHold(): a recorded run whose path holds the start position, paused from its first tick, so
// the loop accepts jogs; Start replaces it). Pauses, resumes and jogs are recorded in the run's
// events (recordEvent()).

#include <QObject>
#include <QTimer>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "mtp/hw/StageLinkDriver.h"
#include "mtp/io/Setup.h"
#include "mtp/runtime/RunRecorder.h"
#include "mtp/runtime/RunSession.h"
#include "mtp/runtime/StageLinkBench.h"

namespace mtp {

class EStopState;

/// How a RunController run is recorded: the provenance's kind and parameters, and a hook called on
/// the GUI thread with the recorder and the run's summary just before the record closes (after its
/// last tick was drained): a procedure stores its results there (setFinalParameters, onEvent).
struct RunRecording {
  std::string kind = "trajectory";
  nlohmann::json parameters;
  std::function<void(RunRecorder&, const RunSummary&)> beforeFinish;
};

/// Start / pause / resume / stop / e-stop / parameters / jog, and the 60 Hz drain of a RunSession.
class RunController : public QObject {
  Q_OBJECT
 public:
  static constexpr int kDrainHz = 60;
  /// Camera frames per second the session publishes for the camera dock.
  static constexpr double kLiveFrameHz = 25.0;

  /// The GUI stops waiting for a camera this long after its own open timeout, s (a back-end that
  /// ignores the timeout cannot hold a start forever).
  static constexpr double kCameraGraceS = 1.5;

  /// Throws ConfigError (naming the key) when the profile's run sections are refused.
  /// `eStop` (not owned; default EStopState::application()) is the latch this controller follows.
  explicit RunController(const Setup& setup, QObject* parent = nullptr, EStopState* eStop = nullptr);
  ~RunController() override;

  /// New profile: applyProfile(setup) is the base of the next runs and its controller parameters
  /// replace the current ones. Throws ConfigError naming the key (and keeps the previous profile).
  void setSetup(const Setup& setup);
  const Setup& setup() const { return setup_; }
  /// The profile's run configuration (applyProfile of the setup, RunConfig defaults elsewhere).
  const RunConfig& profileConfig() const { return profileConfig_; }
  /// Configuration of the current / last session as it was created (controller: at its start).
  const RunConfig& runConfig() const { return runConfig_; }

  /// Limit for opening a hardware camera, s (> 0; default kCameraOpenTimeoutS of hw/CameraSource.h).
  void setCameraOpenTimeoutS(double s);
  double cameraOpenTimeoutS() const { return cameraOpenTimeoutS_; }
  /// True while a start waits for its hardware camera.
  bool connecting() const { return pending_ != nullptr; }

  /// The StageLink drive the next runs use (null = the simulated stage). A run in progress keeps the
  /// drive it started on.
  void setStage(std::shared_ptr<StageLinkDriver> driver) { stage_ = std::move(driver); }
  const std::shared_ptr<StageLinkDriver>& stage() const { return stage_; }
  /// The bench of the current / last run on the StageLink stage (null otherwise).
  StageLinkBench* stageBench() const { return stageBench_.get(); }

  /// Folder every run is recorded into (a .mtprun per run; default: the app data folder's "runs").
  void setRunDirectory(const QString& dir) { runDir_ = dir; }
  const QString& runDirectory() const { return runDir_; }
  /// Run file of the current or last run ("" before the first).
  const QString& lastRunFile() const { return runFile_; }

  /// Creates, records (`recording`) and starts a session with `config` (its controller replaced by
  /// controller()); error (and nothing started) when the config is refused, the run file cannot be
  /// created, the e-stop is latched or a run is active / connecting. With config.cameraSource: Ok
  /// means connecting (see above); the run starts later, or cameraFailed() is emitted.
  Status start(const RunConfig& config, RunRecording recording = {});
  void pause();
  void resume();
  /// Stops the run; while connecting, cancels the start (no run, no cameraFailed()).
  void stop();
  /// Emergency stop: engages the application's latch, which forwards it to the session at once
  /// (cancels a connecting start); start and jog are refused until resetEStop().
  void eStop();
  /// Resets the application's latch (every window, every wizard).
  void resetEStop();
  bool eStopLatched() const;
  EStopState* eStopState() const { return eStopState_; }
  /// New controller parameters; reaches the loop at its next tick (the safe point). During a run
  /// the loop validates them first: a refused set (its error names the gain) changes nothing.
  Status setController(const ControllerParams& params);
  const ControllerParams& controller() const { return controller_; }
  /// Jog one axis by `delta` (µm, rad for θ): the loop ramps its command to the new goal at the
  /// jog limits (LoopCore::jog); refused while a run is running (not paused), without a session
  /// that holds the stage (jogReady()) or while the e-stop is latched.
  Status jog(Axis axis, double delta);
  /// Jogs `axis` to the commanded `position` (µm / rad from the run's start), refused as jog().
  Status jogTo(Axis axis, double position);
  /// The jog of `axis` brakes to a stop (no-op without a session).
  void jogStop(Axis axis);
  /// Jog speed and acceleration of `axis` for the session ("bad_jog" naming the value).
  Status setJogLimits(Axis axis, const JogLimits& limits);
  /// Jog commands sent to the session are not all taken yet, or an axis still moves (the drained
  /// progress, ≤ 200 ms old).
  bool jogBusy() const;
  /// True when jog() reaches the loop: a paused run or a hold run, no e-stop.
  bool jogReady() const;
  /// Starts a hold run with `base` (its path replaced by holdPath()), paused at once; refused as
  /// start() is. The commanded position starts at the origin (the run's start).
  Status startHold(const RunConfig& base);
  /// Ends a hold run (stop, join — one control period —, drain: runEnded); no-op otherwise.
  void endHold();
  /// The current session is a hold run (startHold()).
  bool holdRun() const { return holdRun_ && session_ != nullptr; }
  /// The hold run's path: the start position held (two points at the origin, 1 s apart).
  static PathPlan holdPath();
  /// Commanded pose of the newest drained tick (stage axes, µm / rad; origin before the first).
  const Pose2& lastDesired() const { return lastDesired_; }
  /// Appends an event to the current run's record (no-op without a recorded run).
  void recordEvent(const std::string& kind, const std::string& text);
  /// Where the sessions' shown targets go (set on every session before it starts; not owned, must
  /// outlive this controller's sessions).
  void setTargetSink(TargetSink* sink) { sink_ = sink; }

  bool hasSession() const { return session_ != nullptr; }
  bool active() const;
  RunProgress progress() const { return progress_; }
  RunSession* session() const { return session_.get(); }
  /// Drains the queues once (the timer calls this; tests may too).
  void drain();

 signals:
  void ticksDrained(const std::vector<mtp::TickSample>& ticks);
  void framesDrained(const std::vector<mtp::FrameSample>& frames);
  void progressChanged(const mtp::RunProgress& progress);
  void runEnded(const mtp::RunSummary& summary);
  void eStopChanged(bool latched);
  void message(const QString& text);
  /// A new frame of the session's vision thread (render vision); GUI thread.
  void liveFrame(const std::shared_ptr<const mtp::LiveFrame>& frame);
  /// End of one drain (kDrainHz while a session exists).
  void drained();
  /// A start began / stopped waiting for its camera `source`.
  void connectingChanged(bool connecting, const QString& source);
  /// The camera answered and the run started on it (`description`: the camera's).
  void cameraConnected(const QString& description);
  /// The camera `source` did not open (missing, refused, timed out): `reason` says why; no run started.
  void cameraFailed(const QString& source, const QString& reason);

 private:
  struct PendingCamera;
  void finishRecording();
  /// start() on the StageLink stage (stage_): its bench, the device's clock, render vision.
  Status startOnStage(RunConfig config, RunRecording recording);
  /// Opens pending->config.cameraSource on a worker thread; pollCamera() takes the answer.
  Status openCameraFor(std::unique_ptr<PendingCamera> pending);
  /// Records and starts a created session (the common end of start() and of a camera's answer).
  Status launch(std::unique_ptr<RunSession> session, const RunConfig& config, RunRecording recording);
  /// Checks the connecting camera (drain timer); starts the run or reports the failure.
  void pollCamera();
  void cancelPending(const QString& why);
  /// The latch changed (from any window): e-stop / reset the session.
  void onEStopChanged(bool latched);
  /// Ok when a jog reaches the loop (see jog()); else why not.
  Status jogAllowed() const;

  Setup setup_;
  RunConfig profileConfig_;
  RunConfig runConfig_;
  ControllerParams controller_;
  double cameraOpenTimeoutS_;
  std::unique_ptr<PendingCamera> pending_;
  std::shared_ptr<StageLinkDriver> stage_;
  std::unique_ptr<StageLinkBench> stageBench_;  // the session's bench: outlives session_ (declared first)
  std::unique_ptr<RunSession> session_;
  std::unique_ptr<RunRecorder> recorder_;
  RunRecording recording_;  ///< of the recorded run (its beforeFinish hook)
  QString runDir_;
  QString runFile_;
  QTimer drainTimer_;
  RunProgress progress_;
  EStopState* eStopState_ = nullptr;
  bool endReported_ = true;
  bool holdRun_ = false;
  std::uint64_t jogSent_ = 0;  ///< jog commands sent to the current session
  bool startingHold_ = false;  ///< start() called by startHold() (does not end the hold run)
  Pose2 lastDesired_;
  TargetSink* sink_ = nullptr;
  std::uint64_t liveSequence_ = 0;
  std::vector<TickSample> tickBuf_;
  std::vector<FrameSample> frameBuf_;
};

}  // namespace mtp
