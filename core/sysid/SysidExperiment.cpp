// Chirp → simulated axis → quantized encoder → ARX(2,1) → held-out validation.
#include "mtp/sysid/SysidExperiment.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

namespace mtp {
namespace {

// Records the encoder angle while `u` drives a plant starting at rest at `angle0`; the two leading
// samples are the rest state (u = 0) so the regression starts from exact initial conditions.
void record(const AxisPlantParams& params, double angle0, const std::vector<double>& u, std::vector<double>& uOut,
            std::vector<double>& yOut, double* maxAbs) {
  AxisPlant plant(params);
  plant.reset(angle0);
  uOut.assign(2, 0.0);
  yOut.assign(2, plant.encoderAngleRad());
  for (double v : u) {
    plant.step(v);
    uOut.push_back(v);
    yOut.push_back(plant.encoderAngleRad());
    if (maxAbs) *maxAbs = std::max(*maxAbs, std::abs(plant.angleRad()));
  }
}

}  // namespace

Result<SysidReport> runSysidExperiment(const AxisPlantParams& plant, const SysidExperimentOptions& options) {
  std::mt19937_64 rng(options.seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double count = 2.0 * std::numbers::pi / plant.encoder.countsPerRev;
  const double dt = plant.dtS;

  SysidReport rep;
  rep.plantArx =
      plant.model.kind == PlantModelKind::Arx && std::abs(plant.model.arx.dtS - dt) < 1e-12
          ? plant.model.arx
          : arxFromMotor(plant.model.kind == PlantModelKind::Arx ? motorFromArx(plant.model.arx) : plant.model.motor,
                         dt);

  const std::vector<double> chirp = chirpSignal(options.chirp, dt);
  record(plant, unit(rng) * count, chirp, rep.input, rep.output, &rep.maxAbsAngleRad);
  rep.samples = static_cast<int>(rep.input.size());
  Result<ArxParams> est = estimateArx21(rep.input, rep.output, dt, options.estimator);
  if (!est) return est.error();
  rep.estimated = *est;
  const std::span<const double> uc(rep.input), yc(rep.output);
  rep.estimationFitPercent = fitPercent(yc.subspan(2), simulateArx(rep.estimated, uc.subspan(2), yc[1], yc[0]));

  // Held-out record: seeded multisine, six tones log-uniform in [0.5, 20] Hz, peak ≤ chirp amplitude.
  std::vector<double> freq(6), phase(6);
  for (int k = 0; k < 6; ++k) {
    freq[static_cast<std::size_t>(k)] = 0.5 * std::pow(40.0, unit(rng));
    phase[static_cast<std::size_t>(k)] = 2.0 * std::numbers::pi * unit(rng);
  }
  std::vector<double> uv(static_cast<std::size_t>(std::llround(options.validationS / dt)));
  for (std::size_t n = 0; n < uv.size(); ++n) {
    double s = 0.0;
    for (std::size_t k = 0; k < 6; ++k)
      s += std::sin(2.0 * std::numbers::pi * freq[k] * static_cast<double>(n + 1) * dt + phase[k]);
    uv[n] = options.chirp.amplitudeV * s / 6.0;
  }
  std::vector<double> uval, yval;
  record(plant, unit(rng) * count, uv, uval, yval, nullptr);
  const std::span<const double> uvs(uval), yvs(yval);
  rep.fitPercent = fitPercent(yvs.subspan(2), simulateArx(rep.estimated, uvs.subspan(2), yvs[1], yvs[0]));

  // Fig 5.12: V_in = 5 V for 5 s on the plant and on the model.
  const std::vector<double> step(static_cast<std::size_t>(std::llround(5.0 / dt)), 5.0);
  std::vector<double> us, ys;
  record(plant, 0.0, step, us, ys, nullptr);
  const std::span<const double> uss(us), yss(ys);
  rep.stepError = stepErrorBound(yss.subspan(2), simulateArx(rep.estimated, uss.subspan(2), yss[1], yss[0]), dt);
  return rep;
}

}  // namespace mtp
