#include "mtp/command/PathGenerators.h"
#include "mtp/command/CommandErrc.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace mtp {
namespace {

// Appends a straight move from the last point to (x, y, θ) at `speed`, sampled every `dt`.
void appendMove(PathPlan& plan, double x, double y, double theta, double speed, double dt) {
  const PathPoint a = plan.points.empty() ? PathPoint{} : plan.points.back();
  if (plan.points.empty()) plan.points.push_back(a);
  const double len = std::hypot(x - a.xUm, y - a.yUm);
  if (len <= 0 && theta == a.thetaRad) return;
  const double dur = std::max(len / speed, dt);
  const int n = std::max(1, static_cast<int>(std::ceil(dur / dt)));
  for (int i = 1; i <= n; ++i) {
    const double w = static_cast<double>(i) / n;
    plan.points.push_back(
        {a.tS + w * dur, a.xUm + w * (x - a.xUm), a.yUm + w * (y - a.yUm), a.thetaRad + w * (theta - a.thetaRad)});
  }
}

}  // namespace

PathPlan hysteresisPath(double dtS) {
  constexpr int kPoints = 471;
  constexpr double kK = 2.0, kH = 0.4;
  PathPlan plan{"hysteresis", {}};
  plan.points.reserve(kPoints);
  const double m0 = std::tanh(-kK);
  for (int i = 0; i < kPoints; ++i) {
    const double phi = 2.0 * std::numbers::pi * i / (kPoints - 1);
    const double h = -std::cos(phi);
    const double m = std::tanh(kK * (h - kH * std::sin(phi)));
    plan.points.push_back({i * dtS, 1500.0 * (1.0 - std::cos(phi)), 1500.0 * (m - m0) / (2.0 * std::tanh(kK)), 0.0});
  }
  plan.points.back().xUm = 0;  // closed loop: exactly back at the start
  plan.points.back().yUm = 0;
  return plan;
}

PathPlan linePath(double dxUm, double dyUm, double speedUmS, double sampleDtS) {
  PathPlan plan{"line", {}};
  appendMove(plan, dxUm, dyUm, 0, speedUmS, sampleDtS);
  return plan;
}

PathPlan circlePath(double radiusUm, double speedUmS, double sampleDtS) {
  PathPlan plan{"circle", {}};
  const double dur = 2 * std::numbers::pi * radiusUm / speedUmS;
  const int n = std::max(8, static_cast<int>(std::ceil(dur / sampleDtS)));
  for (int i = 0; i <= n; ++i) {
    const double a = 2 * std::numbers::pi * i / n;
    plan.points.push_back({dur * i / n, radiusUm * (1 - std::cos(a)), -radiusUm * std::sin(a), 0});
  }
  plan.points.back().xUm = 0;
  plan.points.back().yUm = 0;
  return plan;
}

PathPlan rasterPath(double widthUm, double pitchUm, int lines, double speedUmS, double sampleDtS) {
  PathPlan plan{"raster", {}};
  double x = 0, y = 0;
  for (int l = 0; l < lines; ++l) {
    x = (l % 2 == 0) ? widthUm : 0.0;
    appendMove(plan, x, y, 0, speedUmS, sampleDtS);
    if (l + 1 < lines) {
      y += pitchUm;
      appendMove(plan, x, y, 0, speedUmS, sampleDtS);
    }
  }
  return plan;
}

PathPlan pointToPointPath(const std::vector<Pose2>& targets, double speedUmS, double dwellS, double sampleDtS) {
  PathPlan plan{"point-to-point", {PathPoint{}}};
  for (const Pose2& t : targets) {
    appendMove(plan, t.x, t.y, t.theta, speedUmS, sampleDtS);
    if (dwellS > 0) {
      PathPoint p = plan.points.back();
      p.tS += dwellS;
      plan.points.push_back(p);
    }
  }
  return plan;
}

const std::vector<std::string>& builtinPathNames() {
  static const std::vector<std::string> names{"hysteresis", "line", "circle", "raster", "point-to-point"};
  return names;
}

std::string builtinPathList() {
  std::string list;
  for (const std::string& n : builtinPathNames()) list += (list.empty() ? "" : ", ") + n;
  return list;
}

Result<PathPlan> builtinPath(const std::string& name) {
  if (name == "hysteresis") return hysteresisPath();
  if (name == "line") return linePath(2000, 1000, 1000);
  if (name == "circle") return circlePath(1000, 1500);
  if (name == "raster") return rasterPath(2000, 300, 5, 1500);
  if (name == "point-to-point")
    return pointToPointPath({Pose2{1000, 0, 0}, Pose2{1000, 1000, 0}, Pose2{0, 1000, 0}, Pose2{0, 0, 0}}, 1000, 0.5);
  return Result<PathPlan>::fail(CommandErrc::UnknownPath,
                                "'" + name + "' is not a built-in path (built-in paths: " + builtinPathList() + ")");
}

}  // namespace mtp
