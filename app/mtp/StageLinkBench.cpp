#include "StageLinkBench.h"

#include <cmath>

#include "CliErrc.h"
#include "mtp/runtime/RunBench.h"

namespace mtp::cli {

Result<std::unique_ptr<StageLinkBench>> StageLinkBench::open(const Setup& setup, const RunConfig& config,
                                                             const std::string& spec) {
  std::unique_ptr<StageLinkBench> b(new StageLinkBench());
  auto sim = makeRunBench(setup, config, true);
  if (!sim.ok()) return sim.error();
  b->sim_ = std::move(sim).value();
  auto d = StageLinkDriver::open(spec);
  if (!d.ok()) return d.error();
  b->driver_ = std::move(d).value();
  const auto runPeriodNs = static_cast<std::int64_t>(std::llround(1e9 / config.controlHz));
  if (b->driver_->periodNs() != runPeriodNs)
    return Error{CliErrc::StagePeriod, b->driver_->describe() + " runs at a " +
                                           std::to_string(b->driver_->periodNs() / 1000) + " µs period, the run at " +
                                           std::to_string(runPeriodNs / 1000) + " µs (control.hz): they must match"};
  const SimulatedBench& s = *b->sim_;
  CameraModel cam = setup.camera;
  cam.invMagnification = s.trueInvMagnification();
  LcdGeometry lcd = setup.lcd;
  lcd.pitchVUm = s.truePitchVUm();
  StageLinkDriver* driver = b->driver_.get();
  b->camera_ = std::make_unique<SimulatedCamera>(
      cam, lcd, setup.target.pattern, s.truth(),
      [driver](std::int64_t t) {
        const auto e = driver->encoderAt(t);
        return Pose2{e[0], e[1], e[2]};
      },
      b->sim_->lcd());
  return b;
}

Bench StageLinkBench::bench() { return Bench{driver_.get(), camera_.get(), &sim_->lcd(), &driver_->clock()}; }

}  // namespace mtp::cli
