#pragma once
// The one simulated bench, for runs and calibrations alike: a SimulatedStage (physical plant), a
// SimulatedLcd on it (the target sink), a SimulatedCamera that renders the LCD from the stage's
// pose at the exposure time (pull), and a SimulatedClock (virtual or real time) that advances the
// plant. bench() hands out the four interfaces; the truth (true pose, true optics, the exact x̄ of
// the model sensor) is read beside the data path — by recorders, statistics and tests — never by
// the loop itself. Geometry: SimulatedCamera.h. Thread: owned by the run's / calibration's owner;
// see each part for its threads.

#include <memory>

#include "mtp/hw/Bench.h"
#include "mtp/io/Setup.h"
#include "mtp/sim/ModelSensor.h"
#include "mtp/sim/SimulatedCamera.h"
#include "mtp/sim/SimulatedClock.h"
#include "mtp/sim/SimulatedLcd.h"
#include "mtp/sim/SimulatedStage.h"
#include "mtp/sim/SimulationTruth.h"

namespace mtp {

/// Simulated stage + LCD + camera + clock with known truth.
class SimulatedBench {
 public:
  SimulatedBench(const Setup& setup, const SimulationTruth& truth, bool realTime = false);
  SimulatedBench(const SimulatedBench&) = delete;
  SimulatedBench& operator=(const SimulatedBench&) = delete;

  /// The interfaces a run or a calibration uses.
  Bench bench();
  /// Restarts the time base at t0Ns (real-time runs start on the wall clock).
  void startAt(std::int64_t t0Ns);

  SimulatedStage& stage() { return *stage_; }
  const SimulatedStage& stage() const { return *stage_; }
  SimulatedLcd& lcd() { return *lcd_; }
  SimulatedCamera& camera() { return *camera_; }
  SimulatedClock& clock() { return *clock_; }
  const ModelSensor& modelSensor() const { return *sensor_; }
  const SimulationTruth& truth() const { return truth_; }
  /// The centre placement (the start target of runs and calibrations).
  TargetPlacement centrePlacement() const;
  /// True M⁻¹ and V of the simulated optics.
  double trueInvMagnification() const;
  double truePitchVUm() const;

 private:
  Setup setup_;
  SimulationTruth truth_;
  std::unique_ptr<SimulatedStage> stage_;
  std::unique_ptr<SimulatedLcd> lcd_;
  std::unique_ptr<SimulatedCamera> camera_;
  std::unique_ptr<SimulatedClock> clock_;
  std::unique_ptr<ModelSensor> sensor_;
};

}  // namespace mtp
