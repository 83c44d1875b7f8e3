// Geometric errors of the XY table (leadscrew pitch, squareness, thermal drift).
#include "mtp/control/StageGeometricErrors.h"

#include <cmath>
#include <numbers>

namespace mtp {

StageGeometricErrors StageGeometricErrors::typical() {
  StageGeometricErrors e;
  e.pitchAmplitudeXUm = 1.5;
  e.pitchAmplitudeYUm = 1.5;
  e.cumulativeXPpm = 50.0;
  e.cumulativeYPpm = 30.0;
  e.squarenessRad = 100e-6;
  e.thermalDriftXUm = 5.0;
  e.thermalDriftYUm = 3.0;
  return e;
}

Eigen::Vector2d applyGeometricErrors(const StageGeometricErrors& e, double xNomUm, double yNomUm, double tS) {
  const double k = e.pitchPeriodUm > 0 ? 2.0 * std::numbers::pi / e.pitchPeriodUm : 0.0;
  const double growth = e.thermalTimeConstantS > 0 ? -std::expm1(-std::max(tS, 0.0) / e.thermalTimeConstantS) : 1.0;
  const double xAxis = xNomUm + e.pitchAmplitudeXUm * std::sin(k * xNomUm + e.pitchPhaseRad) +
                       e.cumulativeXPpm * 1e-6 * xNomUm + e.thermalDriftXUm * growth;
  const double yAxis = yNomUm + e.pitchAmplitudeYUm * std::sin(k * yNomUm + e.pitchPhaseRad) +
                       e.cumulativeYPpm * 1e-6 * yNomUm + e.thermalDriftYUm * growth;
  return {xAxis + yAxis * std::sin(e.squarenessRad), yAxis * std::cos(e.squarenessRad)};
}

}  // namespace mtp
