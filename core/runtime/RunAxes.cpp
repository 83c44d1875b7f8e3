// RunAxes: the run's three AxisLoops from its configuration.
#include "mtp/runtime/RunAxes.h"

#include <algorithm>
#include <optional>

#include "mtp/control/AxisPlant.h"
#include "mtp/control/MotorModel.h"
#include "mtp/control/XYThetaStage.h"

namespace mtp {
namespace {

// Steady-state speed per volt of a model axis: outputPerRad·β/α (eq. 5.5).
double speedPerVolt(const ArxParams& arx, double outputPerRad) {
  const MotorParams m = motorFromArx(arx);
  return outputPerRad * m.betaRadPerS2PerV / m.alphaPerS;
}

}  // namespace

std::array<double, 3> RunAxes::outputPerRad() {
  const AxisPlantParams xy;
  return {xy.outputPerRad, xy.outputPerRad, XYThetaStageParams::defaultThetaAxis().outputPerRad};
}

std::array<double, 3> RunAxes::unitsPerCount() {
  const EncoderParams enc;
  std::array<double, 3> u = outputPerRad();
  for (double& v : u) v *= 2.0 * 3.14159265358979323846 / enc.countsPerRev;
  return u;
}

Result<std::array<AxisLoop, 3>> RunAxes::create(const RunConfig& config) {
  const double dt = 1.0 / config.controlHz;
  const AxisGains* g[3] = {&config.controller.x, &config.controller.y, &config.controller.theta};
  // Ĝ: the identified ARX mapped to the continuous motor (eq. 5.9 inverted) and discretised
  // exactly, as the plant is: the published coefficients of eq. 5.10 are rounded so that
  // 1 + a1 + a2 ≠ 0, and an ARX model taken as it stands drifts in proportion to the position it
  // holds (a pole at z = 1.0000865), which the correction d̄ would then have to carry.
  auto physical = [](const ArxParams& arx) { return PlantModel{PlantModelKind::Continuous, arx, motorFromArx(arx)}; };
  const PlantModel models[3] = {physical(config.model.x), physical(config.model.y),
                                physical(XYThetaStageParams::defaultThetaAxis().model.arx)};
  const std::array<double, 3> perRad = outputPerRad();
  // History long enough for the longest delay a frame can have (latency + two vision periods).
  const double maxDelay = config.latencyS + 2.0 / std::max(config.visionHz, 0.01) + 1.0;
  std::optional<AxisLoop> axes[3];
  for (int a = 0; a < 3; ++a) {
    SmithPredictorParams pp;
    pp.model = models[a];
    pp.dtS = dt;
    // X/Y: the model output is the axis position (x̄ = x_target − x_offset − x̂_pos); θ: the angle.
    pp.outputPerRad = perRad[static_cast<std::size_t>(a)];
    // The friction threshold is calibrated for X and Y only; θ keeps the linear model.
    pp.variant = config.controller.encoderAidedModel ? PredictorVariant::EncoderAided
                 : a < 2                             ? config.model.variant
                                                     : PredictorVariant::Linear;
    pp.frictionThresholdV = config.model.frictionThresholdV;
    pp.historyTicks = static_cast<int>(std::min(2e6, std::max(4096.0, maxDelay * config.controlHz)));
    auto axis =
        AxisLoop::create(*g[a], config.controller.saturationV, dt, speedPerVolt(models[a].arx, pp.outputPerRad), pp);
    if (!axis.ok()) return axis.error();
    axes[a].emplace(std::move(axis).value());
  }
  return std::array<AxisLoop, 3>{std::move(*axes[0]), std::move(*axes[1]), std::move(*axes[2])};
}

}  // namespace mtp
