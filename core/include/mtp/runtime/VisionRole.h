#pragma once
// The vision role as the control loop sees it (Fig 6.11-6.13): it schedules exposures at f_V.B.
// (every tick for ideal vision; LIFO: no faster than the latency), hands each job to the worker
// (inline on a virtual clock, or through a queue to a vision thread), and delivers the
// measurements whose ready time (exposure + latency) has come, each with the LCD shift that was
// shown at its exposure, looked up by time in the target history (eq. 5.12 multi-rate: the loop
// applies d̄ = x̄ − x̂(t_exposure)). A frame whose exposure window holds a target change
// (FrameSample::straddlesTargetChange) is delivered with both candidate shifts: the loop keeps it
// only when one of them puts the stage where the predictor says it was (pickShownShift). Only
// hardware cameras have a window (exposure, time-stamp uncertainty); the synthetic camera exposes
// at the tick, before the tick's target change.
// A value-type block: expose()/deliver() never allocate (fixed queues and ring); not thread-safe
// (the control thread; the queues are the only thing shared with the vision thread).

#include <Eigen/Core>
#include <memory>
#include <optional>

#include "mtp/base/TimedRing.h"
#include "mtp/runtime/FrameSample.h"
#include "mtp/runtime/RunConfig.h"
#include "mtp/runtime/SpscQueue.h"
#include "mtp/runtime/VisionWorker.h"

namespace mtp {

/// What was on the LCD from a time on: the shift (Σ jumps of target − offset) and the placement.
struct ShownTarget {
  Eigen::Vector2d shiftUm{0, 0};
  TargetPlacement placement;
};

/// For a frame whose exposure window holds a target change from shift `before` to `after` (LCD µm):
/// 0 (before) or 1 (after), the one whose measured position (shift − x̄, eq. 6.1) lies within a
/// quarter of the jump of the predictor's ŝ at the exposure (`predictedUm`); none when neither
/// does (a frame showing both targets, or a predictor off by more than that) or the shifts agree.
std::optional<int> pickShownShift(const Eigen::Vector2d& measuredUm, const Eigen::Vector2d& predictedUm,
                                  const Eigen::Vector2d& before, const Eigen::Vector2d& after);

/// Exposure scheduling, job hand-off and delivery of measurements.
class VisionRole {
 public:
  /// `worker`: the inline worker (virtual clock); null when a vision thread processes the jobs.
  VisionRole(const RunConfig& config, double dtS, std::unique_ptr<VisionWorker> worker);

  /// Tick at tNs (run time runTimeS): exposes a frame when one is due. True when it did.
  bool expose(std::int64_t tNs, double runTimeS);
  /// Records that `shown` is on the LCD from tNs on.
  void targetShown(std::int64_t tNs, const ShownTarget& shown) { history_.push(tNs, shown); }
  /// Delivers every measurement ready at tNs: apply(frame, shownAtExposure, other), `other` what
  /// was shown after the change for a frame whose window holds one (frame.straddlesTargetChange;
  /// shownAtExposure and frame.target are then from before it), else null.
  template <typename Apply>
  void deliver(std::int64_t tNs, Apply&& apply) {
    FrameSample f;
    while (true) {
      if (worker_) {
        if (!pending_.peekReady(tNs, f)) break;
      } else if (!results_.tryPop(f)) {
        break;
      }
      if (f.exposureHalfWindowNs > 0) observeExposure(f.exposureMidNs, f.exposureHalfWindowNs);
      const ShownTarget at = history_.at(f.exposureMidNs).value_or(history_.latest().value_or(ShownTarget{}));
      f.target = at.placement;
      // A frame whose exposure window (± its half-width w) holds a target change may show either
      // target, or both: the loop decides by its predictor; a change of placement alone (same
      // shift) cannot be told apart, and the frame is not used.
      if (f.valid && f.exposureHalfWindowNs > 0) {
        const auto before = history_.at(f.exposureMidNs - f.exposureHalfWindowNs);
        const auto after = history_.at(f.exposureMidNs + f.exposureHalfWindowNs);
        if (before && after && before->shiftUm != after->shiftUm) {
          f.straddlesTargetChange = true;
          f.target = before->placement;
          const ShownTarget other = *after;
          apply(f, before->shiftUm, &other);
          continue;
        }
        if (before && after && !(before->placement == after->placement)) {
          f.valid = false;
          f.straddlesTargetChange = true;
        }
      }
      apply(f, at.shiftUm, static_cast<const ShownTarget*>(nullptr));
    }
  }
  /// Whether a target shown at tNs would fall in the exposure window of a frame a free-running
  /// hardware camera is expected to take (frames with exposureHalfWindowNs > 0): the windows
  /// t_k = m + k·P ± w are predicted from the latest delivered frame's mid-exposure m and window w
  /// and the camera's period P, the shortest spacing of delivered frames refined by their
  /// multiples (eq. VR-1: P ← P + (Δ/round(Δ/P) − P)/8). False until two such frames came, and
  /// when the windows cover most of the period (waiting would not find a gap).
  bool inExposureWindow(std::int64_t tNs) const;
  /// Moves the time base by dNs (real-time start).
  void shiftTime(std::int64_t dNs) { nextExposureNs_ += dNs; }

  SpscQueue<FrameJob>& jobs() { return jobs_; }
  SpscQueue<FrameSample>& results() { return results_; }
  /// Frames the inline queue or the job queue could not take (a stalled vision thread).
  std::uint64_t droppedJobs() const { return jobs_.dropped() + pending_.dropped; }
  double latencyS() const { return latencyS_; }

 private:
  // Inline measurements waiting for their ready time (FIFO, fixed capacity).
  struct Pending {
    static constexpr std::size_t kCapacity = 256;
    std::array<FrameSample, kCapacity> items{};
    std::size_t head = 0, size = 0;
    std::uint64_t dropped = 0;
    void push(const FrameSample& f);
    bool peekReady(std::int64_t tNs, FrameSample& out);
  };

  void observeExposure(std::int64_t midNs, std::int64_t halfWindowNs);

  RunConfig config_;
  bool ideal_;
  double latencyS_;
  std::int64_t latencyNs_;
  std::int64_t exposurePeriodNs_;
  std::int64_t nextExposureNs_ = 0;
  std::uint64_t frameIndex_ = 0;
  // The hardware camera's exposure grid (inExposureWindow): latest mid-exposure, window, period.
  std::int64_t gridMidNs_ = 0, gridHalfWindowNs_ = 0;
  double gridPeriodNs_ = 0;
  std::unique_ptr<VisionWorker> worker_;
  Pending pending_;
  SpscQueue<FrameJob> jobs_{256};
  SpscQueue<FrameSample> results_{256};
  TimedRing<ShownTarget, 4096> history_;
};

}  // namespace mtp
