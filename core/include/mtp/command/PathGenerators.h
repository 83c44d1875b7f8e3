#pragma once
// Built-in path plans (stage axes, µm, s). All start at the origin at t = 0.

#include <string>
#include <vector>

#include "mtp/base/Result.h"
#include "mtp/command/PathPlan.h"

namespace mtp {

/// The hysteresis path of Fig 6.14 (our reconstruction: 471 points, 3 × 1.5 mm, closed loop).
/// With i = 0..470, φ = 2π·i/470, H = −cos φ (sweeps −1 → 1 → −1), k = 2, h = 0.4:
///   X = 1500·(1 − cos φ) µm                                  (0 … 3000 µm)
///   M = tanh(k·(H − h·sin φ))    (lower branch while H rises, upper while it falls)
///   Y = 1500·(M − M₀)/(2·tanh k) µm, M₀ = tanh(−k)          (0 … ≈1500 µm)
/// θ = 0; points `dtS` apart (default 0.01 s → 4.7 s, peak speed ≈ 2.5 mm/s).
PathPlan hysteresisPath(double dtS = 0.01);
/// Straight line from the origin to (dx, dy) at constant speed.
PathPlan linePath(double dxUm, double dyUm, double speedUmS, double sampleDtS = 0.01);
/// Full circle of radius r starting and ending at the origin (centre at (r, 0)).
PathPlan circlePath(double radiusUm, double speedUmS, double sampleDtS = 0.01);
/// Boustrophedon raster: `lines` passes of length `widthUm` along X, `pitchUm` apart in Y.
PathPlan rasterPath(double widthUm, double pitchUm, int lines, double speedUmS, double sampleDtS = 0.01);
/// Point-to-point moves at `speedUmS` through `targets` (µm), dwelling `dwellS` at each.
PathPlan pointToPointPath(const std::vector<Pose2>& targets, double speedUmS, double dwellS, double sampleDtS = 0.01);

/// Names of the built-in paths, in menu order: "hysteresis", "line", "circle", "raster",
/// "point-to-point". The one list the workbench's path chooser, its --autorun and `mtp simulate
/// --path` accept.
const std::vector<std::string>& builtinPathNames();
/// builtinPathNames() joined with ", " (for messages).
std::string builtinPathList();
/// The built-in path `name` (every caller gets the identical plan):
///   hysteresis      hysteresisPath() (Fig 6.14)
///   line            (0, 0) → (2000, 1000) µm at 1000 µm/s
///   circle          radius 1000 µm at 1500 µm/s
///   raster          5 passes of 2000 µm, 300 µm apart, at 1500 µm/s
///   point-to-point  (1000, 0) → (1000, 1000) → (0, 1000) → (0, 0) µm at 1000 µm/s, 0.5 s dwell
/// Error CommandErrc::UnknownPath (naming `name` and the built-ins) for any other name.
Result<PathPlan> builtinPath(const std::string& name);

}  // namespace mtp
