// JogAxes: the ramped jog of X, Y, θ stepped by the loop (see JogAxes.h).
#include "mtp/runtime/JogAxes.h"
#include "mtp/command/CommandErrc.h"

#include <cmath>
#include <string>

namespace mtp {

JogLimits JogAxes::defaultLimits(int axis) {
  return axis == 2 ? JogLimits{.speed = 5e-3, .accel = 5e-3 / 0.2} : JogLimits{.speed = 500, .accel = 500 / 0.2};
}

JogAxes::JogAxes()
    : axes_{JogProfile(0.0, defaultLimits(0)), JogProfile(0.0, defaultLimits(1)), JogProfile(0.0, defaultLimits(2))} {}

Status JogAxes::setLimits(int axis, const JogLimits& limits) {
  if (axis < 0 || axis > 2)
    return Status::fail(CommandErrc::BadJog, "jog axis " + std::to_string(axis) + " (0 X, 1 Y, 2 θ)");
  if (Status s = axes_[static_cast<std::size_t>(axis)].setLimits(limits); !s) return s;
  return Ok{};
}

void JogAxes::moveBy(int axis, double delta) {
  if (axis < 0 || axis > 2 || !std::isfinite(delta)) return;
  JogProfile& p = axes_[static_cast<std::size_t>(axis)];
  p.moveTo(p.goal() + delta);
}

void JogAxes::moveTo(int axis, double goal) {
  if (axis < 0 || axis > 2 || !std::isfinite(goal)) return;
  axes_[static_cast<std::size_t>(axis)].moveTo(goal);
}

void JogAxes::stop(int axis) {
  if (axis < 0 || axis > 2) return;
  axes_[static_cast<std::size_t>(axis)].stop();
}

void JogAxes::hold() {
  for (JogProfile& p : axes_)
    if (!p.done()) p.reset(p.position());
}

void JogAxes::step(double dtS) {
  for (JogProfile& p : axes_) (void)p.advance(dtS);
}

bool JogAxes::done() const {
  for (const JogProfile& p : axes_)
    if (!p.done()) return false;
  return true;
}

}  // namespace mtp
