#include "mtp/calib/CalibrationRig.h"
#include "mtp/calib/CalibErrc.h"

#include <cmath>

namespace mtp {

CalibrationRig::CalibrationRig(Setup setup, const Bench& bench, RigPacing pacing, double controlPeriodS)
    : setup_(std::move(setup)),
      bench_(bench),
      pacing_(pacing),
      periodS_(controlPeriodS > 0 ? controlPeriodS : 0.001),
      layout_(setup_.target) {
  if (setup_.safety.travelXUm) travel_.xUm = *setup_.safety.travelXUm;
  if (setup_.safety.travelYUm) travel_.yUm = *setup_.safety.travelYUm;
  if (!bench_.clock) bench_.clock = &hostClock_;
  nowNs_ = bench_.clock->nowNs();
}

void CalibrationRig::tick() {
  const auto periodNs = static_cast<std::int64_t>(std::llround(periodS_ * 1e9));
  const ClockWait w = bench_.clock->waitUntil(nowNs_ + periodNs, periodNs);
  // The next period boundary; a late wake-up skips the periods it missed.
  nowNs_ += periodNs * (1 + w.missed);
}

Status CalibrationRig::drive(const std::array<double, 3>& volts) {
  if (!bench_.stage)
    return Status::fail(CalibErrc::NoStage, "this calibration needs a stage drive and the rig has none");
  if (eStopEngaged()) {
    bench_.stage->stop();
    return Status::fail(CalibErrc::Estop, "emergency stop is engaged: the stage was stopped");
  }
  for (double v : volts)
    if (!std::isfinite(v)) {
      bench_.stage->stop();
      return Status::fail(CalibErrc::BadVoltage, "non-finite drive voltage: the stage was stopped");
    }
  // A device-clocked drive (hw/StageLinkDriver) answers the frame its read() returned last: read
  // the newest first, so that a procedure that drives without reading still answers every period.
  (void)bench_.stage->read();
  Status s = bench_.stage->drive(volts);
  if (s) driving_ = true;
  return s;
}

void CalibrationRig::stop() {
  driving_ = false;
  if (bench_.stage) bench_.stage->stop();
}

StageReadout CalibrationRig::read() const { return bench_.stage ? bench_.stage->read() : StageReadout{}; }

Result<std::int64_t> CalibrationRig::showTarget(const TargetPlacement& placement) {
  if (!bench_.target) return Result<std::int64_t>::fail(CalibErrc::NoTargetSink, "the rig has no target display");
  TargetState st;
  st.placement = placement;
  st.shownNs = nowNs_;
  st.sequence = ++targetSequence_;
  return bench_.target->show(st);
}

Status CalibrationRig::setLayout(const TargetLayout& layout) {
  if (!layoutHook_) {
    if (layout == layout_) return Ok{};
    return Status::fail(CalibErrc::Unsupported, "the target display cannot change the target layout");
  }
  auto s = layoutHook_(layout);
  if (s) layout_ = layout;
  return s;
}

Result<CameraFrame> CalibrationRig::capture() {
  if (!bench_.camera)
    return Result<CameraFrame>::fail(CalibErrc::NoCamera, "this calibration needs a camera and the rig has none");
  // Real time: the procedure's thread cannot answer the device while it captures and estimates.
  if (pacing_ == RigPacing::RealTime && driving_) stop();
  return bench_.camera->capture(nowNs_);
}

TargetPlacement CalibrationRig::centrePlacement() const {
  TargetPlacement p;
  p.stripeIndex = 3 * (setup_.lcd.columns / 2) + 1;
  p.rowIndex = setup_.lcd.rows / 2;
  return p;
}

}  // namespace mtp
