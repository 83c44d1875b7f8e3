#include "mtp/runtime/RunBench.h"

#include "mtp/io/JsonFields.h"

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

StageGeometricErrors profileGeometricErrors(const Setup& setup) {
  StageGeometricErrors e = demoGeometricErrors();
  const JsonFields root(setup.document, "");
  const JsonFields stage = root.object("stage", true);
  if (!stage.has("geometric_errors")) return e;
  const JsonFields g = stage.object("geometric_errors");
  e.pitchAmplitudeXUm = g.number("pitch_amplitude_x_um", e.pitchAmplitudeXUm);
  e.pitchAmplitudeYUm = g.number("pitch_amplitude_y_um", e.pitchAmplitudeYUm);
  e.pitchPeriodUm = g.positive("pitch_period_um", e.pitchPeriodUm);
  e.cumulativeXPpm = g.number("cumulative_x_ppm", e.cumulativeXPpm);
  e.cumulativeYPpm = g.number("cumulative_y_ppm", e.cumulativeYPpm);
  e.squarenessRad = g.number("squareness_rad", e.squarenessRad);
  e.thermalDriftXUm = g.number("thermal_drift_x_um", e.thermalDriftXUm);
  e.thermalDriftYUm = g.number("thermal_drift_y_um", e.thermalDriftYUm);
  e.thermalTimeConstantS = g.positive("thermal_time_constant_s", e.thermalTimeConstantS);
  return e;
}

}  // namespace

Result<SimulationTruth> runSimulationTruth(const Setup& setup, const RunConfig& config) {
  SimulationTruth t = SimulationTruth::forRuns(config.seed, 1.0 / config.controlHz);
  if (config.geometricErrors) {
    try {
      t.geometricErrors = profileGeometricErrors(setup);
    } catch (const std::exception& e) {
      return Error{"bad_config", e.what()};
    }
  }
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
