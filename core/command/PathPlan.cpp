#include "mtp/command/PathPlan.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mtp {
namespace {

// XY distance from (x, y) to the segment a–b, µm.
double segmentDistance(const PathPoint& a, const PathPoint& b, double x, double y) {
  const double dx = b.xUm - a.xUm, dy = b.yUm - a.yUm;
  const double l2 = dx * dx + dy * dy;
  const double w = std::clamp(l2 > 0 ? ((x - a.xUm) * dx + (y - a.yUm) * dy) / l2 : 0.0, 0.0, 1.0);
  return std::hypot(x - (a.xUm + w * dx), y - (a.yUm + w * dy));
}

}  // namespace

double PathPlan::durationS() const { return points.empty() ? 0.0 : points.back().tS; }

PathPoint PathPlan::sample(double tS) const {
  if (points.empty()) return PathPoint{tS, 0, 0, 0};
  if (tS <= points.front().tS) return PathPoint{tS, points.front().xUm, points.front().yUm, points.front().thetaRad};
  if (tS >= points.back().tS) return PathPoint{tS, points.back().xUm, points.back().yUm, points.back().thetaRad};
  const auto it =
      std::upper_bound(points.begin(), points.end(), tS, [](double t, const PathPoint& p) { return t < p.tS; });
  const PathPoint& b = *it;
  const PathPoint& a = *(it - 1);
  const double span = b.tS - a.tS;
  const double w = span > 0 ? (tS - a.tS) / span : 1.0;
  return PathPoint{tS, a.xUm + w * (b.xUm - a.xUm), a.yUm + w * (b.yUm - a.yUm),
                   a.thetaRad + w * (b.thetaRad - a.thetaRad)};
}

double PathPlan::lengthUm() const {
  double len = 0;
  for (std::size_t i = 1; i < points.size(); ++i)
    len += std::hypot(points[i].xUm - points[i - 1].xUm, points[i].yUm - points[i - 1].yUm);
  return len;
}

double PathPlan::distanceUm(double x, double y) const {
  if (points.empty()) return std::hypot(x, y);
  if (points.size() == 1) return std::hypot(x - points[0].xUm, y - points[0].yUm);
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 1; i < points.size(); ++i) {
    best = std::min(best, segmentDistance(points[i - 1], points[i], x, y));
  }
  return best;
}

double PathPlan::distanceNearUm(double x, double y, double tS, double windowS) const {
  if (points.size() < 2) return distanceUm(x, y);
  auto byTime = [](const PathPoint& p, double t) { return p.tS < t; };
  // Segments [i−1, i] with t(i) ≥ tS − w and t(i−1) ≤ tS + w.
  std::size_t first =
      static_cast<std::size_t>(std::lower_bound(points.begin(), points.end(), tS - windowS, byTime) - points.begin());
  std::size_t last =
      static_cast<std::size_t>(std::lower_bound(points.begin(), points.end(), tS + windowS, byTime) - points.begin());
  first = std::clamp<std::size_t>(first, 1, points.size() - 1);
  last = std::clamp<std::size_t>(last, first, points.size() - 1);
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = first; i <= last; ++i) {
    best = std::min(best, segmentDistance(points[i - 1], points[i], x, y));
  }
  return best;
}

PathPlan PathPlan::relativeToStart() const {
  PathPlan out{name, points};
  if (out.points.empty()) return out;
  const PathPoint p0 = points.front();
  for (auto& p : out.points) {
    p.tS -= p0.tS;
    p.xUm -= p0.xUm;
    p.yUm -= p0.yUm;
    p.thetaRad -= p0.thetaRad;
  }
  return out;
}

}  // namespace mtp
