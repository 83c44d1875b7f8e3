#pragma once
// A calibration rig on the simulated bench (sim/SimulatedBench.h, the same bench runs use): the
// physical plant, the LCD on the stage, the synthetic camera rendering it from the stage's pose,
// and the virtual clock — with a settable truth, so that a calibration can be checked against what
// it should find (e.g. truth M⁻¹ 7.9 while the profile says 7.6641). Geometry: SimulatedCamera.h
// (the θ axis is the rotary camera mount, Fig 4.2).
// Thread: one thread (the calibration worker) uses the rig.

#include <Eigen/Core>
#include <memory>

#include "mtp/calib/CalibrationRig.h"
#include "mtp/sim/SimulatedBench.h"
#include "mtp/sim/SimulationTruth.h"

namespace mtp {

/// A CalibrationRig over the simulated bench with known truth.
class SimulatedRig {
 public:
  SimulatedRig(const Setup& setup, const SimulationTruth& truth = {});
  ~SimulatedRig();
  SimulatedRig(const SimulatedRig&) = delete;
  SimulatedRig& operator=(const SimulatedRig&) = delete;

  CalibrationRig& rig() { return *rig_; }
  const SimulationTruth& truth() const { return bench_->truth(); }
  SimulatedBench& bench() { return *bench_; }
  /// The simulated plant (state, applied voltages).
  const XYThetaStage& plant() const;
  /// The plant parameters in use (motor model, friction per axis).
  const XYThetaStageParams& stageParams() const;
  /// True M⁻¹ and V of the simulated optics.
  double trueInvMagnification() const { return bench_->trueInvMagnification(); }
  double truePitchVUm() const { return bench_->truePitchVUm(); }
  /// Where the rotation axis of the camera mount crosses the image, px.
  Eigen::Vector2d trueRotationAxisPx() const;

 private:
  Setup setup_;
  std::unique_ptr<SimulatedBench> bench_;
  std::unique_ptr<CalibrationRig> rig_;
};

}  // namespace mtp
