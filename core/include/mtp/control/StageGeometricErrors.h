#pragma once
// Geometric errors of the XY stage that only a direct sensor (the camera looking at the LCD) sees:
// the encoders measure shaft angles, the true table position differs by leadscrew pitch error
// (periodic per revolution + cumulative), XY squareness and slow thermal growth. These are the errors
// MTP exists to remove. All zero by default; typical() gives small documented values.

#include "mtp/geometry/Pose2.h"

namespace mtp {

/// Error parameters (µm, rad, s). Each axis: e(x) = A·sin(2πx/P + φ) + c·x + drift(t).
struct StageGeometricErrors {
  double pitchAmplitudeXUm = 0.0;  ///< periodic leadscrew error amplitude, X
  double pitchAmplitudeYUm = 0.0;  ///< periodic leadscrew error amplitude, Y
  double pitchPeriodUm = 250.0;    ///< one leadscrew revolution = 2π·L_CAM = 250 µm
  double pitchPhaseRad = 0.0;
  double cumulativeXPpm = 0.0;          ///< cumulative lead error, X (1 ppm = 1 µm per m)
  double cumulativeYPpm = 0.0;          ///< cumulative lead error, Y
  double squarenessRad = 0.0;           ///< Y axis leans towards +X by this angle (x += y·sin γ)
  double thermalDriftXUm = 0.0;         ///< final thermal offset X: d(t) = D·(1 − e^{−t/τ})
  double thermalDriftYUm = 0.0;         ///< final thermal offset Y
  double thermalTimeConstantS = 600.0;  ///< τ of the thermal drift
  bool operator==(const StageGeometricErrors&) const = default;

  /// Small, plausible values for a leadscrew table: 1.5 µm periodic, 50 ppm cumulative X / 30 ppm Y,
  /// 100 µrad squareness, 5 µm / 3 µm thermal growth with τ = 600 s.
  static StageGeometricErrors typical();
};

/// True table position for nominal (encoder-derived, error-free) axis positions xNomUm, yNomUm at time tS.
Eigen::Vector2d applyGeometricErrors(const StageGeometricErrors& e, double xNomUm, double yNomUm, double tS);

}  // namespace mtp
