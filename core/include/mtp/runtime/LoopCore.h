#pragma once
// The steppable closed loop of chapter 6 over a Bench (hw/Bench.h): a composition of the blocks
// HostProtocol (H_m), VisionRole (exposures, hand-off, delivery), AxisLoop ×3 (PID, lead-lag,
// feed-forward, saturation, Smith predictor), SafetyMonitor and RunStatistics, advanced one
// control period per tick() at nowNs(). The caller waits on the bench's clock for nowNs() first
// (a simulated bench's clock advances the plant to it). No clock reads, sleeps, logging,
// allocation or exceptions inside tick().
//
// Per tick at time t (synchronisation of Fig 6.12/6.13):
//  1. vision: an exposure when due (the bench's camera captures at t); measurements whose ready time
//     has come are applied: d̄ = x̄ − x̂(t_exposure) (eq. 5.12, multi-rate), with the LCD shift shown
//     at the exposure (target history, by time);
//  2. host: at f_T.P. slots the next target (H_m) is shown (visible from t + 1 ns: after the frame
//     exposed at t); the shift re-initialises the model by the jump of the target (eq. 6.11);
//  3. control: path progress, feedback ŝ = x̂ + d̄ (or encoder / held measurement), the safety rules,
//     the drive (zero unless running or paused without an e-stop), the predictor's model step.
// The truth of a simulated bench (its true pose) is read beside the data path: for the statistics
// and TickSample::truth only. Frames: x̂, x̄ in LCD axes (= stage axes here), µm; θ in rad.

#include <functional>
#include <memory>

#include "mtp/base/Result.h"
#include "mtp/command/JogProfile.h"
#include "mtp/hw/Bench.h"
#include "mtp/io/Setup.h"
#include "mtp/runtime/FrameSample.h"
#include "mtp/runtime/RunConfig.h"
#include "mtp/runtime/RunProgress.h"
#include "mtp/runtime/RunSummary.h"
#include "mtp/runtime/SpscQueue.h"
#include "mtp/runtime/TickSample.h"
#include "mtp/runtime/VisionWorker.h"

namespace mtp {

class SimulatedBench;

/// One closed-loop run, advanced tick by tick.
class LoopCore {
 public:
  /// Checks the config (rates, path limits, gains, vision mode availability) and builds the loop
  /// on `bench` (not owned; its stage and clock are required, its camera for render vision).
  /// `simulation`: the simulated bench behind it, for the truth and the model sensor of ideal /
  /// model vision (null on hardware). `inlineVision`: frames processed inside tick() (virtual
  /// clock); otherwise jobs() / results() carry them to and from a vision thread (makeWorker()).
  static Result<std::unique_ptr<LoopCore>> create(const Setup& setup, const RunConfig& config, const Bench& bench,
                                                  const SimulatedBench* simulation, bool inlineVision = true);
  ~LoopCore();

  /// Advances one control period at nowNs(). No-op once done().
  void tick();
  /// The next tick comes `missed` periods late: those ticks are skipped (counted, never replayed),
  /// and `missed` periods in a row beyond SafetyLimits::maxMissedTicks fault the run ("overrun").
  void skipTicks(std::int64_t missed);
  /// Records the lateness of the tick about to run against its schedule, µs (real-time pacing).
  void addLateness(double latenessUs);
  /// The drive's clock gave no frame in time (Pacing::Device): fault "stage_link".
  void linkLost();
  /// Path finished and settled, stopped, faulted or out of time.
  bool done() const;
  std::int64_t periodNs() const;
  /// Time of the next tick (ns on the run's time base, starting at startNs).
  std::int64_t nowNs() const;
  void setStartNs(std::int64_t startNs);

  // Commands (same thread as tick(); RunSession forwards them at a tick boundary).
  void pause();
  void resume();
  /// Ends the run at this tick, in any state (also with a latched e-stop: done() becomes true).
  void stop();
  /// Emergency stop: drive zero at once, latched until resetEStop(); the loop keeps ticking (the
  /// safety rules still watch the stage) until stop() or resetEStop().
  void eStop();
  void resetEStop();
  /// New gains, applied at the next tick with integrators kept; RuntimeErrc::BadConfig naming the gain (and
  /// nothing changed) when a gain is not finite or out of range.
  Status setController(const ControllerParams& params);
  /// Checks controller parameters as setController() does (any thread).
  static Status checkController(const ControllerParams& params, double controlHz);
  /// Jog (paused or idle, no e-stop; refused otherwise): the goal of `axis` (0 X, 1 Y, 2 θ) moves
  /// by `delta` (µm, rad) from the path's command; the loop ramps to it (runtime/JogAxes, stepped
  /// every tick, its velocity fed forward). Every jog command counts in progress().jogCommands.
  void jog(int axis, double delta);
  /// Jog (as jog()) of `axis` to the commanded `position` (stage frame from the run's start, µm /
  /// rad: TickSample::desired), i.e. the jog goal = position − the path's command held now.
  void jogTo(int axis, double position);
  /// The jog of `axis` brakes to a stop.
  void jogStop(int axis);
  /// Jog speed and acceleration of `axis`; "bad_jog" naming the value (nothing changes).
  Status setJogLimits(int axis, const JogLimits& limits);

  RunState state() const;
  RunProgress progress() const;
  RunSummary summary() const;
  const TickSample& lastTick() const;

  /// Observers called from tick() (same thread) for every tick / delivered frame.
  void onTick(std::function<void(const TickSample&)> f);
  void onFrame(std::function<void(const FrameSample&)> f);
  /// A display that also shows every target (e.g. the GUI's target window beside a simulated
  /// LCD); optional, not owned. The bench's own target sink is always shown first.
  void setDisplay(TargetSink* display);
  /// Replaces the bench's camera (a hardware camera opened after create(); before the vision
  /// thread's makeWorker()). Not owned.
  void setCamera(Camera* camera);

  /// Threaded vision: jobs produced by tick(), results consumed by tick().
  SpscQueue<FrameJob>& jobs();
  SpscQueue<FrameSample>& results();
  /// A worker for a vision thread on the bench's camera (or the model sensor).
  VisionWorker makeWorker() const;

 private:
  LoopCore();
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mtp
