#pragma once
// TrajectoryDigest: what the trajectory report shows of a run's ticks (Fig 6.29/6.30), computed
// in one pass over RunFileReader::forEachTick in memory bounded by the plot resolution and the
// deviation sample count, not by the run's length (an 8-hour run at 1 kHz is 28.8 M ticks).
//
// Per tick: the actual position (simulated truth where recorded, else the vision measurement
// held by the loop), the following error actual − desired, the predictor error ē of eq.
// 6.16–6.18 as the loop recorded it, the drive voltage. Every `deviationStride`-th tick: the
// distance of the actual position from the desired polyline (repeated points removed), searched
// within ±window polyline points of the tick's own; the look-ahead needs `window` later points,
// so a sampled tick waits in a bounded queue until they have arrived (or the stream ends).
// Velocity: central difference over ±halfWidth ticks.

#include <cstddef>
#include <deque>
#include <vector>

#include "mtp/io/RunRecords.h"
#include "mtp/widgets/DecimatedRows.h"

namespace mtp {

class TrajectoryDigest {
 public:
  struct Options {
    std::size_t expectedTicks = 0;         ///< the run file's tick count (sets the initial strides)
    std::size_t plotPoints = 4000;         ///< rows kept per plotted series, at least
    std::size_t deviationSamples = 20000;  ///< deviation samples kept, at least
    std::size_t window = 600;              ///< polyline points searched either side of a tick's own
    std::size_t halfWidth = 5;             ///< ±ticks of the velocity's central difference
  };

  /// Running sums of one quantity; NaN figures when nothing finite was added.
  struct Moments {
    std::size_t n = 0;
    double sum = 0, sumSq = 0, maxAbs = 0;
    void add(double v);
    double mean() const;
    double rms() const;
    double maxAbsOrNaN() const;
  };

  /// One deviation sample: the tick's time, actual position and distance from the path (µm).
  struct Deviation {
    double t_s = 0, x_um = 0, y_um = 0, dev_um = 0;
  };

  explicit TrajectoryDigest(const Options& options);

  void add(const TickRecord& tick);
  /// Resolves the deviation samples still waiting for look-ahead; call once after the last add.
  void finish();

  std::size_t ticks() const { return ticks_; }
  double firstT() const { return firstT_; }
  double lastT() const { return lastT_; }
  /// Whether the first tick carried the simulation's truth (the actual position's source).
  bool truth() const { return truth_; }

  /// Columns: t, desired x, desired y, actual x, actual y, voltage x, voltage y.
  const DecimatedRows<7>& samples() const { return samples_; }
  /// Columns: t, desired v_x, desired v_y, actual v_x, actual v_y (µm/s).
  const DecimatedRows<5>& velocity() const { return velocity_; }
  /// Columns: t, ē x, ē y (µm); ticks without ē are left out, never counted as 0.
  const DecimatedRows<3>& predictorError() const { return predictorError_; }
  const std::vector<Deviation>& deviations() const { return deviations_; }

  const Moments& followingX() const { return followX_; }
  const Moments& followingY() const { return followY_; }
  const Moments& predictorX() const { return predX_; }
  const Moments& predictorY() const { return predY_; }
  /// RMS of the planar ē over the ticks that carry both axes (RunRecords' predictorErrorRmsUm).
  double predictorPlanarRms() const;

 private:
  struct Point {
    double x, y;
  };
  struct Pending {
    std::size_t poly;  // absolute polyline index of the tick's own desired point
    Deviation d;
  };
  struct Recent {
    double t, dx, dy, ax, ay;
  };
  void resolveReady(bool all);
  double distance(const Pending& p) const;
  void keepDeviation(const Deviation& d);

  Options opt_;
  std::size_t ticks_ = 0;
  double firstT_ = 0, lastT_ = 0;
  bool truth_ = false;
  DecimatedRows<7> samples_;
  DecimatedRows<5> velocity_;
  DecimatedRows<3> predictorError_;
  std::size_t deviationStride_ = 1;
  std::vector<Deviation> deviations_;
  std::deque<Point> poly_;
  std::size_t polyBase_ = 0;   // absolute index of poly_.front()
  std::size_t polyCount_ = 0;  // polyline points seen
  std::deque<Pending> pending_;
  std::deque<Recent> recent_;
  Moments followX_, followY_, predX_, predY_;
  double predPlanarSumSq_ = 0;
  std::size_t predPlanarN_ = 0;
};

}  // namespace mtp
