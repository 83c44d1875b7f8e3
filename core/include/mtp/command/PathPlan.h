#pragma once
// A path plan: the desired stage pose as a function of time, in stage axes (µm, rad). Points are
// joined by straight segments (linear interpolation in time); before the first / after the last
// point the plan holds the end point.

#include <string>
#include <vector>

#include "mtp/geometry/Pose2.h"

namespace mtp {

/// One sample of a path plan: time (s) and the desired stage pose (stage axes, µm / rad).
struct PathPoint {
  double tS = 0;
  double xUm = 0;
  double yUm = 0;
  double thetaRad = 0;
  bool operator==(const PathPoint&) const = default;
};

/// A time-parameterised path: points with strictly increasing tS (first at tS = 0 after normalise()).
struct PathPlan {
  std::string name;
  std::vector<PathPoint> points;

  bool empty() const { return points.empty(); }
  /// tS of the last point (0 for an empty plan).
  double durationS() const;
  /// Linear interpolation at time t (clamped to the ends). Empty plan → origin.
  PathPoint sample(double tS) const;
  /// Sum of the XY segment lengths, µm.
  double lengthUm() const;
  /// Shortest XY distance (µm) from point (x, y) to the polyline (one point → distance to it).
  double distanceUm(double xUm, double yUm) const;
  /// Shortest XY distance (µm) from (x, y) to the part of the polyline whose times overlap
  /// [tS − windowS, tS + windowS]: O(log n + segments in the window), for a per-tick deviation.
  double distanceNearUm(double xUm, double yUm, double tS, double windowS) const;
  /// Plan shifted so the first point is at t = 0 and at the origin (relative motion from the start).
  PathPlan relativeToStart() const;
  bool operator==(const PathPlan&) const = default;
};

}  // namespace mtp
