#pragma once
// Mapping a camera's own clock (its frame timestamps, ns of device time) to the host's monotonic
// clock, and a frame's device timestamp to its mid-exposure time on the host.
//
// Model. A frame whose timestamp marks the device time d arrives on the host at
//   a = h(d) + L + J,   h(d) = c0 + (1 + ρ)·d                                        (1)
// where h is the device→host clock map (offset c0, drift ρ, slow in time), L ≥ 0 the fixed part of
// the delay from the marked event to the arrival (`fixedDelayNs`: the rest of the exposure when the
// timestamp marks its start, readout, the frame's transmission at wire speed) and J ≥ 0 the
// variable part (interrupt moderation, scheduling; heavy tailed, but with samples near 0).
// The offsets o = a − d of the recent frames lie on or above the line c0 + L + ρ·d; their lower
// convex hull (the lower envelope) estimates it. Of the hull's edges the one over the mean device
// time of the window is the line below every point that is highest on average (it maximises
// Σ line(dᵢ), i.e. minimises the mean gap, a linear programme whose optimum is a hull edge), so
//   h(d) ≈ d + line(d) − L                                                              (2)
// The window slides (`windowNs`, at most kCapacity frames), which tracks a drifting ρ; the slope
// is held within ±maxDriftPpm (then the line is the hull's supporting line of that slope).
//
// Exposure. With exposure time E, the mid-exposure time on the host is
//   t_mid = h(d) + E/2   when the timestamp marks the exposure start,
//   t_mid = h(d) − E/2   when it marks the exposure end.                              (3)
//
// Error estimate. The envelope sits above the true floor by the smallest variable delay seen near
// the query time; its spread is estimated by the gap of the lowest residuals above the line (the
// 2 % quantile of oᵢ − line(dᵢ)), plus the extrapolation of the slope's uncertainty from the
// window's centre to the query (|d − d̄| × gap / half-window).
//
// A value type: no threads, no allocation after construction (fixed buffers), no exceptions.

#include <array>
#include <cstddef>
#include <cstdint>

namespace mtp {

/// What a camera's frame timestamp marks.
enum class TimestampMark { ExposureStart, ExposureEnd };

/// Device-clock → host-monotonic mapping from frame arrivals, by the lower envelope of
/// arrival − device time (eq. 1–3 above).
class DeviceClockMapping {
 public:
  static constexpr std::size_t kCapacity = 2048;

  struct Options {
    /// Fixed delay L from the marked event to the earliest possible arrival, ns (eq. 1).
    std::int64_t fixedDelayNs = 0;
    /// Sliding window of frames used for the envelope, ns of device time.
    std::int64_t windowNs = 20'000'000'000;
    /// Largest drift |ρ| believed (crystal oscillators: ±100 ppm and less). While the window is
    /// short a hull edge's slope is mostly jitter; the slope is held within this bound (the
    /// bounded linear programme: the supporting line of that slope).
    double maxDriftPpm = 250;
  };

  DeviceClockMapping() : DeviceClockMapping(Options{}) {}
  explicit DeviceClockMapping(Options options);

  /// Adds one complete frame: its device timestamp (ns of device time) and its host arrival
  /// (monotonic ns). A device time that goes backwards (camera reset, wrap) restarts the mapping.
  void addArrival(std::int64_t deviceNs, std::int64_t hostArrivalNs);

  /// True once at least one frame was added.
  bool ready() const { return count_ > 0; }
  /// Host monotonic time of device time `deviceNs` (eq. 2); the last arrival − L before ready().
  std::int64_t hostTimeNs(std::int64_t deviceNs) const;
  /// Host mid-exposure time of a frame stamped `deviceNs` with exposure `exposureNs` (eq. 3).
  std::int64_t midExposureNs(std::int64_t deviceNs, std::int64_t exposureNs, TimestampMark mark) const;
  /// Estimated error of hostTimeNs(deviceNs), ns (see above); large (1 s) before two frames.
  std::int64_t estimatedErrorNs(std::int64_t deviceNs) const;
  /// The estimated drift ρ of the device clock against the host's (eq. 1: > 0 when the device
  /// clock runs fast), dimensionless. The envelope's slope s = do/dd = −ρ/(1 + ρ).
  double driftEstimate() const { return -slope_ / (1.0 + slope_); }
  /// Frames in the window; restarts after the device clock went backwards.
  std::size_t windowFrames() const { return count_; }
  std::uint64_t restarts() const { return restarts_; }

 private:
  struct Point {
    double d;  // device ns − base
    double o;  // (arrival − device) ns − base offset
  };
  void rebuild();
  const Point& at(std::size_t i) const { return ring_[(head_ + i) % kCapacity]; }

  Options opt_;
  std::array<Point, kCapacity> ring_{};
  std::array<std::size_t, kCapacity> hull_{};  // indices (0..count_-1 from head_) of the lower hull
  std::array<double, kCapacity> scratch_{};
  std::size_t head_ = 0, count_ = 0, hullSize_ = 0;
  std::int64_t baseDeviceNs_ = 0, baseOffsetNs_ = 0, lastDeviceNs_ = 0, lastArrivalNs_ = 0;
  bool based_ = false;
  double intercept_ = 0, slope_ = 0, meanD_ = 0, gap_ = 1e9, halfSpan_ = 1;
  std::uint64_t restarts_ = 0;
};

}  // namespace mtp
