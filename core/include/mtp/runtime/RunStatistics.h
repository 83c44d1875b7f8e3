#pragma once
// The figures of merit of a run, computed once, tick by tick, and read by the CLI, the GUI, run
// files and reports (RunSummary): deviation of the stage from the desired path (the true pose on a
// simulated bench, geometric errors included; the encoders on hardware), the predictor error ē of
// eq. 6.16–6.18 (simulation: the ideal feedback x̄ vs ŝ), velocity stops (Fig 6.16 b), frame,
// target and code counts, tick lateness (O(1), LatenessHistogram), missed ticks, and the stop
// after an e-stop (time until every axis is below 1 µm/s (1 µrad/s for θ), distance travelled).
// A value-type block: the add*() calls never allocate or throw. Units: µm, rad, s, ns.

#include <cstdint>

#include "mtp/command/PathPlan.h"
#include "mtp/geometry/Pose2.h"
#include "mtp/runtime/LatenessHistogram.h"
#include "mtp/runtime/RunSummary.h"

namespace mtp {

/// Running statistics of one run.
class RunStatistics {
 public:
  /// `path` relative to the start (kept by pointer: it must outlive the statistics), control period.
  RunStatistics(const PathPlan* path, double dtS);

  /// One tick: the stage `pose` (truth or encoders), path progress τ, whether the path is in
  /// progress and running, and whether the run is over (deviation no longer counted). Deviation
  /// with τ at or past the path's duration is the settling deviation (RunSummary::settleDevUm).
  void addTick(std::int64_t tNs, const Pose2& pose, const Pose2& jog, double pathT, bool running, bool finished);
  /// ē of one tick (x̄_ideal − ŝ per axis, µm).
  void addPredictorError(double exUm, double eyUm);
  void addLateness(double latenessUs) { lateness_.add(latenessUs); }
  void addMissedTicks(std::uint64_t n) { missedTicks_ += n; }
  void countCapture() { ++framesCaptured_; }
  void countDelivered(bool codeRead, bool parityError);
  void countTargetChange() { ++targetChanges_; }
  /// The e-stop latched at tNs with the stage at `pose`.
  void noteEStop(std::int64_t tNs, const Pose2& pose);

  std::uint64_t framesCaptured() const { return framesCaptured_; }
  std::uint64_t framesDelivered() const { return framesDelivered_; }
  std::uint64_t targetChanges() const { return targetChanges_; }
  const LatenessHistogram& lateness() const { return lateness_; }
  /// Fills the statistics' fields of `s` (deviation, ē, stops, counts, lateness, e-stop).
  void fill(RunSummary& s, double elapsedS, double completionS) const;

 private:
  const PathPlan* path_;
  double dtS_;
  double meanPathSpeed_ = 0;
  double maxDev_ = 0, sumDev2_ = 0;
  double settleDev_ = 0;  ///< after the path's end, until finished
  std::uint64_t devN_ = 0;
  double sumPe2_ = 0;
  std::uint64_t peN_ = 0;
  std::uint64_t targetChanges_ = 0, framesDelivered_ = 0, framesCaptured_ = 0, codes_ = 0, parityErrors_ = 0;
  int velocityStops_ = 0;
  bool moving_ = false;
  bool havePrev_ = false;
  Pose2 prev_;
  double speedFilt_ = 0;
  LatenessHistogram lateness_;
  std::uint64_t missedTicks_ = 0;
  // E-stop: latch time and pose, last time any axis moved at ≥ 1 µm/s, distance from the latch.
  bool eStop_ = false;
  std::int64_t eStopNs_ = 0;
  Pose2 eStopPose_;
  std::int64_t lastMovingNs_ = 0;
  double eStopTravelUm_ = 0;
};

}  // namespace mtp
