#pragma once
// What the simulated hardware really is: the truth a SimulatedBench is built from, and against
// which a calibration or a run can be checked (e.g. true M⁻¹ 7.9 while the profile says 7.6641).
// 0 / empty fields take the profile's value.

#include <Eigen/Core>
#include <cstdint>
#include <optional>

#include "mtp/control/MotorModel.h"
#include "mtp/control/StageGeometricErrors.h"
#include "mtp/optics/RenderSettings.h"

namespace mtp {

/// The simulated bench's physics, optics and noise.
struct SimulationTruth {
  double invMagnification = 0;                     ///< true M⁻¹; 0 = the profile's
  double pitchVUm = 0;                             ///< true V, µm; 0 = the profile's
  bool friction = true;                            ///< X/Y axes have static friction
  double breakawayV = 1.25;                        ///< static friction (breakaway) of X and Y, V
  double coulombFraction = 0.8;                    ///< Coulomb friction as a fraction of breakaway
  double cameraThetaRad = 0.004;                   ///< camera rotation at θ-axis 0 (LCD +X in the image)
  Eigen::Vector2d targetOffsetPx{0.0, 0.0};        ///< centre target vs principal point, px
  Eigen::Vector2d rotationAxisOffsetPx{0.0, 0.0};  ///< rotary mount axis vs principal point, px
  RenderSettings render;                           ///< photometry of the synthetic camera
  std::uint64_t seed = 1;                          ///< frame noise seed
  /// The motor of each axis (X, Y, θ) as identified (ARX eq. 5.8); the plant is simulated from the
  /// continuous DC-motor model it maps to (eq. 5.9 inverted, eq. 5.5), integrator exactly at z = 1.
  ArxParams motorX;
  ArxParams motorY;
  ArxParams motorTheta;
  std::optional<StageGeometricErrors> geometricErrors;  ///< the XY table's errors; none = ideal
  double controlPeriodS = 0.001;                        ///< the drive's period, s
  /// Limit switches at ±limitXUm / ±limitYUm from home (0 = none): beyond them the drive zeroes
  /// itself and reports StageFault::LimitX / LimitY until driven back inside.
  double limitXUm = 0;
  double limitYUm = 0;
  bool operator==(const SimulationTruth&) const = default;

  /// The closed-loop runs' simulation: no friction, camera square to the LCD, target on the
  /// principal point (the loop's reference).
  static SimulationTruth forRuns(std::uint64_t seed, double controlPeriodS);
};

}  // namespace mtp
