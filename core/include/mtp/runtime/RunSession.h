#pragma once
// A closed-loop run on real threads (Fig 6.11) over the simulated bench (sim/SimulatedBench.h; a
// hardware camera may replace its camera): a control std::jthread at f_c (absolute sleeps on the
// monotonic clock, SCHED_FIFO, mlockall and 1 µs timer slack when permitted; a late wake-up skips
// the ticks it missed — counted in the summary, never replayed — and too many in a row fault the
// run as "overrun"),
// a vision std::jthread (camera → estimator, LIFO latest frame; SCHED_FIFO below the control
// thread when permitted), and the host/display role that
// updates the target at f_T.P. and announces when it is shown. All public methods are thread-safe and
// non-blocking (commands are queued and applied by the control thread at the next tick boundary,
// the safe point); the GUI drains ticks() / frames() at 30–60 Hz and polls latestFrame().
//
// Lifetime of the control thread: it runs while the run is active (running / paused) and while an
// e-stop is latched (it holds the drive at zero and accepts resetEStop()). The run is over — the
// thread ends and wait() returns — when the path is done, on stop(), on a fault, and for an
// e-stopped run on resetEStop() or stop(). Jogging is possible while paused.
//
// Hardware camera: RunConfig::cameraSource (render vision only) is opened by create(), or — for a
// caller that must not block on the device (the GUI) — created with CameraOpening::Later and the
// camera opened elsewhere and handed over with attachCamera() before start(). The vision role
// captures from it and runs the real estimator; the stage stays simulated.

#include <atomic>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "mtp/base/Result.h"
#include "mtp/command/JogProfile.h"
#include "mtp/hw/Bench.h"
#include "mtp/io/Setup.h"
#include "mtp/runtime/FrameSample.h"
#include "mtp/runtime/LiveFrame.h"
#include "mtp/runtime/RunConfig.h"
#include "mtp/runtime/RunProgress.h"
#include "mtp/runtime/RunSummary.h"
#include "mtp/runtime/SpscQueue.h"
#include "mtp/runtime/TickSample.h"

namespace mtp {

class Camera;
class LoopCore;
class SimulatedBench;
class TargetSink;

/// Axis index for jog and per-axis arrays: 0 = X, 1 = Y, 2 = θ.
enum class Axis { X = 0, Y = 1, Theta = 2 };

/// When create() opens RunConfig::cameraSource: Now (in create(), as long as the device needs) or
/// Later (the caller opens it, e.g. on a worker thread, and calls attachCamera()).
enum class CameraOpening { Now, Later };

/// Owns one run; create → start → (pause/resume/jog/setController) → stop / eStop → summary.
class RunSession {
 public:
  /// Validates the config (path limits, rates, camera vs vision mode) and builds the loop; with
  /// CameraOpening::Now opens config.cameraSource (error "camera_*" naming it when it is missing).
  /// Error names what is wrong.
  static Result<std::unique_ptr<RunSession>> create(const Setup& setup, const RunConfig& config,
                                                    CameraOpening opening = CameraOpening::Now);
  /// A run on a hardware bench (not owned; it outlives the session): its stage drive and clock
  /// (RunConfig::pacing RealTime: the host's clock; Device: the drive's own frames, missed periods
  /// counted and never replayed, a frame that does not come in time faults "stage_link"), and
  /// its camera for render vision. Ideal / model vision need the simulated bench and are refused.
  static Result<std::unique_ptr<RunSession>> create(const Setup& setup, const RunConfig& config, const Bench& hardware);
  /// The opened config.cameraSource of a session created with CameraOpening::Later (before start();
  /// error RuntimeErrc::CameraNone for a null camera, RuntimeErrc::BadConfig when the config names no camera).
  Status attachCamera(std::unique_ptr<Camera> camera);
  ~RunSession();
  RunSession(const RunSession&) = delete;
  RunSession& operator=(const RunSession&) = delete;

  /// Where shown targets go (e.g. the GUI's target window); call before start(). show() is called
  /// on the control thread and must not block (queue the state, paint on the GUI thread). Not owned.
  void setTargetSink(TargetSink* sink);

  /// Starts the threads (pacing from config: RealTime = wall clock, VirtualClock = as fast as
  /// possible); error RuntimeErrc::CameraNone when config.cameraSource was never opened (CameraOpening::Later).
  Status start();
  void pause();
  void resume();
  /// Ends the run at the next tick (drive to zero) in any state, a latched e-stop included; the
  /// threads end (joined by wait() / the destructor).
  void stop();
  /// Emergency stop: drive to zero immediately, latched until resetEStop() (or stop()).
  void eStop();
  /// Clears a latched e-stop: the run ends as stopped (the e-stop stays in its faults).
  void resetEStop();
  /// New controller parameters, applied at the next tick boundary (integrators kept); refused
  /// (RuntimeErrc::BadConfig naming the gain, nothing changed) when a gain is not finite or out of range.
  Status setController(const ControllerParams& params);
  /// Moves the jog goal of one axis by `delta` (µm, or rad for θ) while paused or idle; the loop
  /// ramps the command to it (LoopCore::jog). Counted in progress().jogCommands when taken.
  void jog(Axis axis, double delta);
  /// Jogs `axis` to the commanded `position` (µm / rad from the run's start; LoopCore::jogTo).
  void jogTo(Axis axis, double position);
  /// The jog of `axis` brakes to a stop (LoopCore::jogStop).
  void jogStop(Axis axis);
  /// Jog speed and acceleration of `axis` (checked here: "bad_jog" naming the value, nothing sent).
  Status setJogLimits(Axis axis, const JogLimits& limits);

  /// True while the control thread runs.
  bool running() const;
  /// Blocks until the run is over (see the lifetime above: an e-stopped run needs resetEStop() or
  /// stop() from another thread first). Only for CLI / tests.
  void wait();

  /// Publication rate of latestFrame(), Hz (default 30; 0 = never). The vision thread publishes a
  /// frame when this much wall time has passed since the last one, with the estimator overlay; it
  /// never waits for a reader (a publication that would wait is skipped). Call before start().
  void setLiveFrameRateHz(double hz);
  /// The newest published frame of the vision thread (render vision on real-time pacing; null
  /// before the first, and always for ideal / model vision). Any thread; cheap (a pointer copy).
  std::shared_ptr<const LiveFrame> latestFrame() const;
  /// Description of the camera the vision role uses ("" for ideal / model vision).
  std::string cameraDescription() const;
  /// True when the vision role captures from a hardware camera (RunConfig::cameraSource).
  bool hardwareCamera() const;
  /// The simulated bench the run drives (null on a hardware bench): a camera attached with
  /// CameraOpening::Later may look at its stage and LCD (e.g. a fake GigE camera rendering them,
  /// on its own thread: both are safe to read from any thread). Lives as long as the session.
  SimulatedBench* simulatedBench() const;
  /// After start(): whether the control thread got SCHED_FIFO and the process's memory is locked
  /// (both need privileges; without them ticks may come late, which the run's events should say).
  bool realtimePriority() const;
  bool memoryLocked() const;
  /// After start(): whether the vision thread got SCHED_FIFO at kVisionPriority (below the control
  /// thread's 80 and a drive reader's 79); false without the privilege or without a vision thread.
  bool visionRealtimePriority() const;
  static constexpr int kVisionPriority = 50;

  /// Consumer side for the GUI (one consumer thread).
  SpscQueue<TickSample>& ticks() { return ticks_; }
  SpscQueue<FrameSample>& frames() { return frames_; }
  /// Snapshot, any thread.
  RunProgress progress() const;
  /// Summary so far (final after wait()).
  RunSummary summary() const;

 private:
  RunSession(const Setup& setup, const RunConfig& config);
  Status build(const Bench& bench);
  void controlThread(std::stop_token st);
  void visionThread(std::stop_token st);

  struct Impl;
  std::unique_ptr<Impl> impl_;
  SpscQueue<TickSample> ticks_{1 << 14};
  SpscQueue<FrameSample> frames_{1 << 10};
};

}  // namespace mtp
