#pragma once
// The simulated calibration bench: the XYθ stage (a StageDriver over control's XYThetaStage),
// a synthetic camera (optics SyntheticCamera) looking at the LCD on the stage, and a target sink
// that puts the displayed target on that LCD — with a settable truth, so a calibration can be
// checked against what it should find (e.g. truth M⁻¹ 7.9 while the profile says 7.6641).
// Geometry: at stage home the centre placement's reference point lands on the principal point
// plus `targetOffsetPx`; moving the stage by (x, y) µm moves the LCD by (x, y) under the camera
// (stage and LCD axes aligned); the θ axis is the rotary camera mount (Fig 4.2), turning the
// camera about the image point principal point + `rotationAxisOffsetPx`.
// Thread: one thread (the calibration worker) uses the rig.

#include <Eigen/Core>
#include <cstdint>
#include <memory>

#include "mtp/calib/CalibrationRig.h"
#include "mtp/control/XYThetaStage.h"
#include "mtp/optics/RenderSettings.h"

namespace mtp {

/// What the simulated hardware really is (0 / NaN fields: take the profile's value).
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
  bool operator==(const SimulationTruth&) const = default;
};

/// A CalibrationRig over simulated hardware with known truth.
class SimulatedRig {
 public:
  SimulatedRig(const Setup& setup, const SimulationTruth& truth = {});
  ~SimulatedRig();
  SimulatedRig(const SimulatedRig&) = delete;
  SimulatedRig& operator=(const SimulatedRig&) = delete;

  CalibrationRig& rig() { return *rig_; }
  const SimulationTruth& truth() const { return truth_; }
  /// The simulated plant (state, applied voltages).
  const XYThetaStage& plant() const;
  /// The plant parameters in use (ARX, friction per axis).
  const XYThetaStageParams& stageParams() const { return params_; }
  /// True M⁻¹ and V of the simulated optics.
  double trueInvMagnification() const;
  double truePitchVUm() const;
  /// Where the rotation axis of the camera mount crosses the image, px.
  Eigen::Vector2d trueRotationAxisPx() const;

 private:
  class Stage;
  class Camera;
  class Sink;
  Setup setup_;
  SimulationTruth truth_;
  XYThetaStageParams params_;
  std::unique_ptr<Stage> stage_;
  std::unique_ptr<Camera> camera_;
  std::unique_ptr<Sink> sink_;
  std::unique_ptr<CalibrationRig> rig_;
};

}  // namespace mtp
