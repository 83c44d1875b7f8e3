#pragma once
// Ramped jog of one axis: a trapezoidal velocity profile computed on line, so the goal may change
// at any time (press-and-hold, release, a new "go to"). From the current position p and velocity v
// it accelerates at ±a up to the jog speed v_max, cruises, and brakes at ∓a so that it comes to
// rest exactly on the goal:
//   v* = sign(s)·min(v_max, v_b),  s = goal − p, v_b the braking curve v² = 2·a·s in discrete
//        form: v_b²/(2a) + v_b·Δt/2 = |s| − sign(s)·v·Δt/2 (still stops on the goal after the step)
//   v ← v* limited to v ± a·Δt,    p ← p + (v_old + v)/2·Δt
// A rest-to-rest move of distance d takes d/v_max + v_max/a (d ≥ v_max²/a) or 2·√(d/a) (a
// triangle). Units are the axis's own: µm, µm/s, µm/s² for X/Y; rad, rad/s, rad/s² for θ. A value
// type; advance() never allocates or throws.

#include "mtp/base/Result.h"

namespace mtp {

/// Jog speed and acceleration of one axis (both finite and > 0).
struct JogLimits {
  double speed = 500;   ///< v_max, unit/s
  double accel = 2500;  ///< a, unit/s²
  bool operator==(const JogLimits&) const = default;
};

/// One axis's ramped jog (see above).
class JogProfile {
 public:
  /// At rest at `position`, goal = position.
  explicit JogProfile(double position = 0.0, JogLimits limits = {});

  /// New speed and acceleration (used from the next advance()); error CommandErrc::BadJog naming the value
  /// when one is not finite or ≤ 0 (the limits stay).
  Status setLimits(const JogLimits& limits);
  const JogLimits& limits() const { return limits_; }
  /// Moves to `goal` from the current state (a moving axis first brakes if it must turn round).
  void moveTo(double goal);
  /// Brakes at a to a stop: the goal becomes the stopping point p + v·|v|/(2a).
  void stop();
  /// Re-homes the profile at rest at `position` (no motion).
  void reset(double position);
  /// Advances by dtS (> 0, s) and returns the new position.
  double advance(double dtS);

  double position() const { return p_; }
  double velocity() const { return v_; }
  double goal() const { return goal_; }
  /// At rest on the goal.
  bool done() const { return p_ == goal_ && v_ == 0.0; }

  /// Duration of a rest-to-rest move of |distance| with `limits`, s (the closed form above).
  static double moveDurationS(double distance, const JogLimits& limits);

 private:
  JogLimits limits_;
  double p_ = 0;
  double v_ = 0;
  double goal_ = 0;
};

}  // namespace mtp
