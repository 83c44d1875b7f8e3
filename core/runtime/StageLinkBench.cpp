#include "mtp/runtime/StageLinkBench.h"

#include <cmath>

#include "mtp/hw/HwErrc.h"
#include "mtp/runtime/RunBench.h"
#include "mtp/runtime/RuntimeErrc.h"

namespace mtp {

std::string StageLinkBench::stageSpec(const Setup& setup, const std::string& override) {
  return !override.empty() ? override : setup.hardware.stage;
}

std::unique_ptr<StageLinkBench> StageLinkBench::over(std::shared_ptr<StageLinkDriver> driver, const Setup& setup,
                                                     const SimulationTruth& truth, const TargetLayout& layout) {
  std::unique_ptr<StageLinkBench> b(new StageLinkBench());
  b->sim_ = std::make_unique<SimulatedBench>(setup, truth, true);
  b->sim_->lcd().setLayout(layout);
  b->driver_ = std::move(driver);
  const SimulatedBench& s = *b->sim_;
  CameraModel cam = setup.camera;
  cam.invMagnification = s.trueInvMagnification();
  LcdGeometry lcd = setup.lcd;
  lcd.pitchVUm = s.truePitchVUm();
  StageLinkDriver* d = b->driver_.get();
  b->camera_ = std::make_unique<SimulatedCamera>(
      cam, lcd, layout.pattern, s.truth(),
      [d](std::int64_t t) {
        const auto e = d->encoderAt(t);
        return Pose2{e[0], e[1], e[2]};
      },
      b->sim_->lcd());
  return b;
}

Result<std::unique_ptr<StageLinkBench>> StageLinkBench::forRun(std::shared_ptr<StageLinkDriver> driver,
                                                               const Setup& setup, const RunConfig& config) {
  if (!driver) return Error{HwErrc::StageOpen, "no StageLink drive connected"};
  if (config.geometricErrors)
    return Error{RuntimeErrc::BadConfig,
                 "a StageLink stage with geometric errors on: the camera renders from the encoders, "
                 "which cannot see the simulated geometric errors"};
  const auto runPeriodNs = static_cast<std::int64_t>(std::llround(1e9 / config.controlHz));
  if (driver->periodNs() != runPeriodNs)
    return Error{RuntimeErrc::StagePeriod, driver->describe() + " runs at a " +
                                               std::to_string(driver->periodNs() / 1000) + " µs period, the run at " +
                                               std::to_string(runPeriodNs / 1000) +
                                               " µs (control.hz): they must match"};
  auto truth = runSimulationTruth(setup, config);
  if (!truth.ok()) return truth.error();
  TargetLayout layout = setup.target;
  layout.offsetCode.enabled = config.protocol == CommandProtocol::DigitalCode;
  return over(std::move(driver), setup, *truth, layout);
}

Result<std::unique_ptr<StageLinkBench>> StageLinkBench::openForRun(const std::string& spec, const Setup& setup,
                                                                   const RunConfig& config) {
  auto d = StageLinkDriver::open(spec);
  if (!d.ok()) return d.error();
  return forRun(std::shared_ptr<StageLinkDriver>(std::move(d).value()), setup, config);
}

Bench StageLinkBench::bench() {
  Camera* camera = hardwareCamera_ ? hardwareCamera_.get() : static_cast<Camera*>(camera_.get());
  return Bench{driver_.get(), camera, &sim_->lcd(), &driver_->clock()};
}

}  // namespace mtp
