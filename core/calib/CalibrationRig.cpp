#include "mtp/calib/CalibrationRig.h"

#include <chrono>
#include <cmath>
#include <thread>

namespace mtp {
namespace {
std::int64_t steadyNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}
}  // namespace

CalibrationRig::CalibrationRig(Setup setup, StageDriver* stage, Camera* camera, TargetSink* target, RigPacing pacing,
                               double controlPeriodS)
    : setup_(std::move(setup)),
      stage_(stage),
      camera_(camera),
      target_(target),
      pacing_(pacing),
      periodS_(controlPeriodS > 0 ? controlPeriodS : 0.001),
      layout_(setup_.target) {
  if (setup_.safety.travelXUm) travel_.xUm = *setup_.safety.travelXUm;
  if (setup_.safety.travelYUm) travel_.yUm = *setup_.safety.travelYUm;
  if (pacing_ == RigPacing::RealTime) {
    realStartNs_ = steadyNs();
    nowNs_ = realStartNs_;
  }
}

void CalibrationRig::tick() {
  const auto periodNs = static_cast<std::int64_t>(std::llround(periodS_ * 1e9));
  if (pacing_ == RigPacing::Simulated) {
    if (stage_) stage_->advance(periodS_);
    nowNs_ += periodNs;
    return;
  }
  // Real time: next period boundary on the monotonic clock (late ticks are not made up).
  const std::int64_t next = nowNs_ + periodNs;
  const std::int64_t now = steadyNs();
  if (next > now) std::this_thread::sleep_for(std::chrono::nanoseconds(next - now));
  nowNs_ = std::max(next, steadyNs() - periodNs);
}

Status CalibrationRig::drive(const std::array<double, 3>& volts) {
  if (!stage_) return Status::fail("no_stage", "this calibration needs a stage drive and the rig has none");
  if (eStopEngaged()) {
    stage_->stop();
    return Status::fail("estop", "emergency stop is engaged: the stage was stopped");
  }
  for (double v : volts)
    if (!std::isfinite(v)) {
      stage_->stop();
      return Status::fail("bad_voltage", "non-finite drive voltage: the stage was stopped");
    }
  return stage_->drive(volts);
}

void CalibrationRig::stop() {
  if (stage_) stage_->stop();
}

StageReadout CalibrationRig::read() const { return stage_ ? stage_->read() : StageReadout{}; }

Result<std::int64_t> CalibrationRig::showTarget(const TargetPlacement& placement) {
  if (!target_) return Result<std::int64_t>::fail("no_target_sink", "the rig has no target display");
  TargetState st;
  st.placement = placement;
  st.shownNs = nowNs_;
  st.sequence = ++targetSequence_;
  return target_->show(st);
}

Status CalibrationRig::setLayout(const TargetLayout& layout) {
  if (!layoutHook_) {
    if (layout == layout_) return Ok{};
    return Status::fail("unsupported", "the target display cannot change the target layout");
  }
  auto s = layoutHook_(layout);
  if (s) layout_ = layout;
  return s;
}

Result<CameraFrame> CalibrationRig::capture() {
  if (!camera_) return Result<CameraFrame>::fail("no_camera", "this calibration needs a camera and the rig has none");
  return camera_->capture(nowNs_);
}

TargetPlacement CalibrationRig::centrePlacement() const {
  TargetPlacement p;
  p.stripeIndex = 3 * (setup_.lcd.columns / 2) + 1;
  p.rowIndex = setup_.lcd.rows / 2;
  return p;
}

}  // namespace mtp
