#pragma once
// A calibration rig whose stage is a StageLink drive (runtime/StageLinkBench: the device's stage
// and clock, the simulated LCD and a synthetic camera rendering it where the device's encoders say
// the stage is). The same procedures as on the simulated rig (calib/SimulatedRig) run on it: each
// rig.tick() waits for the device's next frame (RigPacing::RealTime, the device's period), drive()
// answers the newest frame, and the layout hook changes the simulated LCD's layout.
// `truth` sets the optics the camera renders with (M⁻¹, V, camera rotation, rotation axis offset,
// noise seed); the physics (friction, motor) are the device's.
// Thread: one thread (the calibration worker) uses the rig; the driver's reader thread runs inside.

#include <memory>

#include "mtp/calib/CalibrationRig.h"
#include "mtp/runtime/StageLinkBench.h"

namespace mtp {

/// A CalibrationRig over a StageLink drive.
class StageLinkRig {
 public:
  /// Over a connected driver (not null; shared with whoever connected it).
  StageLinkRig(std::shared_ptr<StageLinkDriver> driver, const Setup& setup, const SimulationTruth& truth = {});
  ~StageLinkRig();
  StageLinkRig(const StageLinkRig&) = delete;
  StageLinkRig& operator=(const StageLinkRig&) = delete;

  CalibrationRig& rig() { return *rig_; }
  StageLinkBench& bench() { return *bench_; }
  StageLinkDriver& driver() { return bench_->driver(); }

 private:
  Setup setup_;
  std::unique_ptr<StageLinkBench> bench_;
  std::unique_ptr<CalibrationRig> rig_;
};

}  // namespace mtp
