#pragma once
// The loop's jog block: the ramped jog of X, Y and θ (command/JogProfile: trapezoidal velocity,
// braking onto the goal) stepped once per control period inside LoopCore's tick, so the commanded
// position moves by v·Δt every period at 1 kHz and its velocity never exceeds the jog speed, however
// late the commands' sender is. The jog is an offset of the path's command (stage frame, µm for X/Y, rad for θ);
// moveBy() shifts the goal, stop() brakes, hold() stands still where it is (e-stop, fault, resume: no motion carried
// over). A value type; step() never allocates or throws.

#include <array>

#include "mtp/base/Result.h"
#include "mtp/command/JogProfile.h"

namespace mtp {

/// Ramped jog offsets of X, Y, θ (see the file comment).
class JogAxes {
 public:
  JogAxes();

  /// Speed and acceleration of `axis` (0 X, 1 Y, 2 θ); error "bad_jog" naming the value, or the
  /// axis, when refused (nothing changes).
  Status setLimits(int axis, const JogLimits& limits);
  /// The goal of `axis` moves by `delta` (the axis accelerates, cruises and brakes onto it).
  void moveBy(int axis, double delta);
  /// The goal of `axis` becomes the offset `goal`.
  void moveTo(int axis, double goal);
  /// Goal of `axis` (the offset it is moving to).
  double goal(int axis) const { return axes_[static_cast<std::size_t>(axis)].goal(); }
  /// `axis` brakes to a stop at its deceleration (continuous jog released).
  void stop(int axis);
  /// Every axis at rest where it is now (no ramp: the drive is off or the path takes over).
  void hold();
  /// Advances every moving axis by dtS (> 0, s).
  void step(double dtS);

  /// Offset of `axis` from the path (µm, rad for θ) and its velocity (unit/s).
  double offset(int axis) const { return axes_[static_cast<std::size_t>(axis)].position(); }
  double velocity(int axis) const { return axes_[static_cast<std::size_t>(axis)].velocity(); }
  const JogLimits& limits(int axis) const { return axes_[static_cast<std::size_t>(axis)].limits(); }
  /// Every axis at rest on its goal.
  bool done() const;

  /// Default jog limits: X/Y 500 µm/s reached in 0.2 s; θ 5 mrad/s in 0.2 s.
  static JogLimits defaultLimits(int axis);

 private:
  std::array<JogProfile, 3> axes_;
};

}  // namespace mtp
