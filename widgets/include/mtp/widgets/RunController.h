#pragma once
// GUI-side owner of one RunSession (core/runtime). The session's own threads run the 1 kHz control
// loop and the vision role; this object only forwards commands (all non-blocking, applied by the
// runtime at its next tick boundary) and drains the session's SPSC queues kDrainHz times a second
// on the GUI thread (a precise QTimer: the GUI's pace, never the loop's), handing the samples to the
// widgets as signals, then emits drained() — the main window replots on it, so every replot has
// fresh data. The session's latest camera frame (published ≤ kLiveFrameHz by its vision thread) is
// handed on as liveFrame when it changed. Lives on the GUI thread.

#include <QObject>
#include <QTimer>
#include <memory>
#include <vector>

#include "mtp/io/Setup.h"
#include "mtp/runtime/RunRecorder.h"
#include "mtp/runtime/RunSession.h"

namespace mtp {

/// Start / pause / resume / stop / e-stop / parameters / jog, and the 50 Hz drain of a RunSession.
class RunController : public QObject {
  Q_OBJECT
 public:
  static constexpr int kDrainHz = 60;
  /// Camera frames per second the session publishes for the camera dock.
  static constexpr double kLiveFrameHz = 25.0;

  explicit RunController(const Setup& setup, QObject* parent = nullptr);
  ~RunController() override;

  void setSetup(const Setup& setup);
  const Setup& setup() const { return setup_; }

  /// Folder every run is recorded into (a .mtprun per run; default: the app data folder's "runs").
  void setRunDirectory(const QString& dir) { runDir_ = dir; }
  const QString& runDirectory() const { return runDir_; }
  /// Run file of the current or last run ("" before the first).
  const QString& lastRunFile() const { return runFile_; }

  /// Creates, records and starts a session; error (and nothing started) when the config is refused,
  /// the run file cannot be created or the e-stop is latched.
  Status start(const RunConfig& config);
  void pause();
  void resume();
  void stop();
  /// Emergency stop: forwarded immediately; latched (start refused) until resetEStop().
  void eStop();
  void resetEStop();
  bool eStopLatched() const { return eStopLatched_; }
  /// New controller parameters; reaches the loop at its next tick (the safe point).
  void setController(const ControllerParams& params);
  const ControllerParams& controller() const { return controller_; }
  /// Jog one axis (µm, rad for θ); refused while a run is active.
  Status jog(Axis axis, double delta);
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

 private:
  void finishRecording();

  Setup setup_;
  ControllerParams controller_;
  std::unique_ptr<RunSession> session_;
  std::unique_ptr<RunRecorder> recorder_;
  QString runDir_;
  QString runFile_;
  QTimer drainTimer_;
  RunProgress progress_;
  bool eStopLatched_ = false;
  bool endReported_ = true;
  TargetSink* sink_ = nullptr;
  std::uint64_t liveSequence_ = 0;
  std::vector<TickSample> tickBuf_;
  std::vector<FrameSample> frameBuf_;
};

}  // namespace mtp
