#pragma once
// Pre-run check of a path plan against the machine's travel, speed and acceleration limits.

#include <cstddef>

#include "mtp/base/Result.h"
#include "mtp/command/PathPlan.h"

namespace mtp {

/// Machine limits in stage axes (travel relative to the start position).
struct PathLimits {
  double travelXUm = 25000;  ///< |x| allowed from the start, µm
  double travelYUm = 25000;
  double maxSpeedUmS = 5000;        ///< per-axis speed, µm/s
  double maxAccelUmS2 = 2000000;    ///< per-axis acceleration, µm/s² (finite differences over the samples)
  double maxDurationS = 28800;      ///< path duration, s (8 h)
  std::size_t maxPoints = 4000000;  ///< samples in a plan (8 h at 10 ms is 2.9 M; 32 B each)
  bool operator==(const PathLimits&) const = default;
};

/// Ok, or error CommandErrc::PathLimits naming the first violating point (index, time, value, limit), or
/// the plan's point count or duration over its limit (checked first, in O(1)).
Status checkPathLimits(const PathPlan& plan, const PathLimits& limits);

}  // namespace mtp
