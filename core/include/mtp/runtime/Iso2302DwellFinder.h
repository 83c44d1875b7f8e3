#pragma once
// The dwells of one axis in a run's tick stream, for the ISO 230-2 test (Iso2302Procedure): a dwell
// is a run of ticks whose commanded position (TickSample::desired) on the axis is constant. At each
// dwell the deviations are the means over the last half of its longest part with one LCD target
// (the hybrid protocol's look-ahead may switch the target up to one step before the next move, and
// x̄ and x_ref must refer to the same target):
//   vision:  x_ref − x̄  (the position behind the vision measurement minus the command, LCD axes =
//            stage axes; the loop's error with its sign reversed, eq. 6.11), µm;
//   truth:   true stage position − command (TickSample::truth: the simulation's truth beside the
//            data path, the encoders on hardware), µm.
// onTick() keeps only the current dwell's samples (memory bounded by the longest dwell). One
// thread at a time.

#include <cstddef>
#include <vector>

#include "mtp/runtime/TickSample.h"

namespace mtp {

/// One dwell: its commanded position and the means over the last half of its measured part.
struct Iso2302Dwell {
  double positionUm = 0;
  double visionUm = 0;  ///< mean x_ref − x̄
  double truthUm = 0;   ///< mean true − commanded
  std::size_t ticks = 0;
};

/// Finds the dwells of axis 0 (X) or 1 (Y) lasting at least `minTicks` ticks with one target.
class Iso2302DwellFinder {
 public:
  Iso2302DwellFinder(int axis, std::size_t minTicks);
  void onTick(const TickSample& t);
  /// Closes the current dwell; the dwells found, in time order.
  const std::vector<Iso2302Dwell>& finish();
  /// The dwells closed so far.
  const std::vector<Iso2302Dwell>& dwells() const { return dwells_; }

 private:
  void close();
  int axis_;
  std::size_t minTicks_;
  double position_ = 0;
  TargetPlacement target_;
  std::size_t segmentStart_ = 0, bestStart_ = 0, bestEnd_ = 0;  // current / longest one-target part
  std::vector<double> vision_, truth_;
  std::vector<Iso2302Dwell> dwells_;
};

}  // namespace mtp
