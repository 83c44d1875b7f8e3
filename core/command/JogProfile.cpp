#include "mtp/command/JogProfile.h"
#include "mtp/command/CommandErrc.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace mtp {

JogProfile::JogProfile(double position, JogLimits limits) : p_(position), goal_(position) {
  if (setLimits(limits).ok()) return;
  limits_ = JogLimits{};
}

Status JogProfile::setLimits(const JogLimits& l) {
  if (!std::isfinite(l.speed) || l.speed <= 0)
    return Status::fail(CommandErrc::BadJog, "jog speed must be finite and > 0 (got " + std::to_string(l.speed) + ")");
  if (!std::isfinite(l.accel) || l.accel <= 0)
    return Status::fail(CommandErrc::BadJog,
                        "jog acceleration must be finite and > 0 (got " + std::to_string(l.accel) + ")");
  limits_ = l;
  return Ok{};
}

void JogProfile::moveTo(double goal) {
  if (std::isfinite(goal)) goal_ = goal;
}

void JogProfile::stop() { goal_ = p_ + v_ * std::abs(v_) / (2.0 * limits_.accel); }

void JogProfile::reset(double position) {
  p_ = goal_ = position;
  v_ = 0;
}

double JogProfile::advance(double dtS) {
  if (!(dtS > 0) || done()) return p_;
  const double a = limits_.accel;
  const double dv = a * dtS;
  const double s = goal_ - p_;
  if (std::abs(v_) <= dv && std::abs(s) <= 0.5 * dv * dtS) {  // within one step of rest on the goal
    p_ = goal_;
    v_ = 0;
    return p_;
  }
  const double dir = s > 0 ? 1.0 : s < 0 ? -1.0 : 0.0;
  // The fastest v' from which the axis still stops on the goal braking at a after this step:
  // v'²/(2a) + v'·Δt/2 ≤ |s| − v·Δt/2 (the discrete form of the braking curve v² = 2·a·s).
  const double rem = std::max(0.0, std::abs(s) - dir * v_ * dtS / 2);
  const double half = 0.5 * dv;
  const double vStar = dir * std::min(limits_.speed, std::sqrt(half * half + 2.0 * a * rem) - half);
  const double v = std::clamp(vStar, v_ - dv, v_ + dv);
  const double step = 0.5 * (v_ + v) * dtS;
  if (dir != 0 && (s - step) * dir <= 0) {  // reaches the goal within this step: rest on it
    p_ = goal_;
    v_ = 0;
    return p_;
  }
  p_ += step;
  v_ = v;
  return p_;
}

double JogProfile::moveDurationS(double distance, const JogLimits& l) {
  const double d = std::abs(distance);
  if (d >= l.speed * l.speed / l.accel) return d / l.speed + l.speed / l.accel;
  return 2.0 * std::sqrt(d / l.accel);
}

}  // namespace mtp
