#pragma once
// Pre-run check of a path plan against the machine's travel, speed and acceleration limits.

#include "mtp/base/Result.h"
#include "mtp/command/PathPlan.h"

namespace mtp {

/// Machine limits in stage axes (travel relative to the start position).
struct PathLimits {
  double travelXUm = 25000;  ///< |x| allowed from the start, µm
  double travelYUm = 25000;
  double maxSpeedUmS = 5000;      ///< per-axis speed, µm/s
  double maxAccelUmS2 = 2000000;  ///< per-axis acceleration, µm/s² (finite differences over the samples)
  bool operator==(const PathLimits&) const = default;
};

/// Ok, or error "path_limits" naming the first violating point (index, time, value, limit).
Status checkPathLimits(const PathPlan& plan, const PathLimits& limits);

}  // namespace mtp
