#pragma once
// The steppable closed loop of chapter 6: host/display, vision and control roles (Fig 6.11)
// advanced one control period per tick() on a caller-supplied time base (virtual clock or the
// real-time thread's schedule). No clock reads, sleeps or logging inside.
//
// Per tick at time t (synchronisation of Fig 6.12/6.13):
//  1. vision: if an exposure is due, a FrameJob is made from the true pose and the target shown at t
//     (processed inline, or queued for the vision thread); measurements whose ready time
//     (exposure + latency) has come are applied: d̄ = x̄ − x̂(t_exposure) (eq. 5.12, multi-rate).
//  2. host: at f_T.P. slots the next target (H_m) is shown; the control role is notified at once and
//     re-initialises the model by the jump of the target (eq. 6.11) and updates x_ref.
//  3. control (f_c): path progress, feedback ŝ = x̂ + d̄ (or encoder / held measurement), PID +
//     lead-lag + velocity feed-forward, saturation, safety checks, drive, plant and model step.
// Frames: predictor states x̂, x̄ in LCD axes (equal to stage axes here), µm; θ in rad.

#include <functional>
#include <memory>

#include "mtp/base/Result.h"
#include "mtp/io/Setup.h"
#include "mtp/runtime/FrameSample.h"
#include "mtp/runtime/RunConfig.h"
#include "mtp/runtime/RunProgress.h"
#include "mtp/runtime/RunSummary.h"
#include "mtp/runtime/SpscQueue.h"
#include "mtp/runtime/TickSample.h"
#include "mtp/runtime/VisionWorker.h"

namespace mtp {

class Camera;
class TargetSink;

/// One closed-loop run, advanced tick by tick.
class LoopCore {
 public:
  /// Checks the config (rates, path limits, vision mode availability) and builds the loop.
  /// `inlineVision`: process frames inside tick() (virtual clock); otherwise jobs() / results()
  /// carry them to and from a vision thread.
  static Result<std::unique_ptr<LoopCore>> create(const Setup& setup, const RunConfig& config,
                                                  bool inlineVision = true);
  ~LoopCore();

  /// Advances one control period; t = startNs + ticks·period. No-op once done().
  void tick();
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
  void eStop();
  void resetEStop();
  void setController(const ControllerParams& params);
  void jog(int axis, double delta);

  RunState state() const;
  RunProgress progress() const;
  RunSummary summary() const;
  const TickSample& lastTick() const;

  /// Observers called from tick() (same thread) for every tick / delivered frame.
  void onTick(std::function<void(const TickSample&)> f);
  void onFrame(std::function<void(const FrameSample&)> f);
  /// Where shown targets go (optional; not owned).
  void setTargetSink(TargetSink* sink);

  /// Threaded vision: jobs produced by tick(), results consumed by tick().
  SpscQueue<FrameJob>& jobs();
  SpscQueue<FrameSample>& results();
  /// A worker for a vision thread, configured like the inline one (it takes the camera set by
  /// setCamera(), so call it once).
  VisionWorker makeWorker();
  /// Hardware camera for render-mode vision (inline: given to the inline worker at once; threaded:
  /// to the next makeWorker()).
  void setCamera(std::unique_ptr<Camera> camera);

 private:
  LoopCore();
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mtp
