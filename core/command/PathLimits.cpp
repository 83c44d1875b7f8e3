#include "mtp/command/PathLimits.h"
#include "mtp/command/CommandErrc.h"

#include <cmath>
#include <sstream>

namespace mtp {

Status checkPathLimits(const PathPlan& plan, const PathLimits& lim) {
  auto fail = [](std::size_t i, double t, const std::string& what, double v, double limit) {
    std::ostringstream os;
    os << "path point " << i << " (t = " << t << " s): " << what << " " << v << " exceeds the limit " << limit;
    return Status(Error{CommandErrc::PathLimits, os.str()});
  };
  if (plan.points.empty()) return Error{CommandErrc::PathLimits, "empty path"};
  if (plan.points.size() > lim.maxPoints)
    return Error{CommandErrc::PathLimits, "the path has " + std::to_string(plan.points.size()) +
                                              " points, over the limit " + std::to_string(lim.maxPoints)};
  if (const double d = plan.points.back().tS - plan.points.front().tS; !(d <= lim.maxDurationS)) {
    std::ostringstream os;
    os << "the path lasts " << d << " s, over the limit " << lim.maxDurationS << " s";
    return Error{CommandErrc::PathLimits, os.str()};
  }
  const PathPoint p0 = plan.points.front();
  double prevVx = 0, prevVy = 0, prevDt = 0;
  for (std::size_t i = 0; i < plan.points.size(); ++i) {
    const PathPoint& p = plan.points[i];
    if (!std::isfinite(p.xUm) || !std::isfinite(p.yUm) || !std::isfinite(p.tS) || !std::isfinite(p.thetaRad))
      return Error{CommandErrc::PathLimits, "path point " + std::to_string(i) + " is not finite"};
    if (std::abs(p.xUm - p0.xUm) > lim.travelXUm)
      return fail(i, p.tS, "X travel (µm)", std::abs(p.xUm - p0.xUm), lim.travelXUm);
    if (std::abs(p.yUm - p0.yUm) > lim.travelYUm)
      return fail(i, p.tS, "Y travel (µm)", std::abs(p.yUm - p0.yUm), lim.travelYUm);
    if (i == 0) continue;
    const PathPoint& q = plan.points[i - 1];
    const double dt = p.tS - q.tS;
    if (!(dt > 0))
      return Error{CommandErrc::PathLimits, "path point " + std::to_string(i) + ": time does not increase"};
    const double vx = (p.xUm - q.xUm) / dt, vy = (p.yUm - q.yUm) / dt;
    if (std::abs(vx) > lim.maxSpeedUmS) return fail(i, p.tS, "X speed (µm/s)", std::abs(vx), lim.maxSpeedUmS);
    if (std::abs(vy) > lim.maxSpeedUmS) return fail(i, p.tS, "Y speed (µm/s)", std::abs(vy), lim.maxSpeedUmS);
    if (i >= 2) {
      const double tau = 0.5 * (dt + prevDt);
      const double ax = (vx - prevVx) / tau, ay = (vy - prevVy) / tau;
      if (std::abs(ax) > lim.maxAccelUmS2)
        return fail(i, p.tS, "X acceleration (µm/s²)", std::abs(ax), lim.maxAccelUmS2);
      if (std::abs(ay) > lim.maxAccelUmS2)
        return fail(i, p.tS, "Y acceleration (µm/s²)", std::abs(ay), lim.maxAccelUmS2);
    }
    prevVx = vx;
    prevVy = vy;
    prevDt = dt;
  }
  return Ok{};
}

}  // namespace mtp
