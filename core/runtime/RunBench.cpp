#include "mtp/runtime/RunBench.h"

namespace mtp {
namespace {

// The periodic pitch error is kept small: at 2 mm/s a 250 µm period is 8 Hz, faster than a 60 Hz
// vision loop corrects.
StageGeometricErrors demoGeometricErrors() {
  StageGeometricErrors e;
  e.pitchAmplitudeXUm = 0.8;
  e.pitchAmplitudeYUm = 0.6;
  e.cumulativeXPpm = 4000;  // 12 µm over 3 mm
  e.cumulativeYPpm = 3000;  // 4.5 µm over 1.5 mm
  e.squarenessRad = 3e-3;   // 4.5 µm over 1.5 mm
  e.thermalDriftXUm = 3.0;
  e.thermalDriftYUm = 2.0;
  e.thermalTimeConstantS = 30;
  return e;
}

}  // namespace

Result<SimulationTruth> runSimulationTruth(const Setup& setup, const RunConfig& config) {
  SimulationTruth t = SimulationTruth::forRuns(config.seed, 1.0 / config.controlHz);
  // The profile's section was validated when it was decoded (io/ProfileCodec).
  if (config.geometricErrors) t.geometricErrors = setup.stage.geometricErrors.value_or(demoGeometricErrors());
  return t;
}

Result<std::unique_ptr<SimulatedBench>> makeRunBench(const Setup& setup, const RunConfig& config, bool realTime) {
  auto truth = runSimulationTruth(setup, config);
  if (!truth.ok()) return truth.error();
  auto bench = std::make_unique<SimulatedBench>(setup, *truth, realTime);
  TargetLayout layout = setup.target;
  layout.offsetCode.enabled = config.protocol == CommandProtocol::DigitalCode;
  bench->lcd().setLayout(layout);
  return bench;
}

}  // namespace mtp
