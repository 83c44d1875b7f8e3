#pragma once
// Sends jog goals to the loop (GUI thread). The loop ramps its command to them itself (runtime/
// JogAxes in LoopCore's tick: trapezoidal velocity at the jog speed, acceleration a = speed /
// kRampS, stepped every control period), so the commanded velocity is smooth at the loop's rate
// whatever the GUI's timing; this object only sends absolute goals (RunController::jogTo), brake
// commands (jogStop) and the limits, and follows the drained progress to know when every axis is at
// rest (RunController::jogBusy()).
//
// Works when idle: without a loop holding the stage it first starts a hold run (the hook
// setHoldStarter(); RunController::startHold()). Refuses, with a message naming the limit, a
// target outside the profile's travel limits (safety.travel_x_um / travel_y_um, relative to the
// run's start) or θ outside ±kThetaRangeRad (the profile has no θ travel); a continuous jog stops
// kTravelMargin of the travel short of the limit. Every jog is recorded in the run's events
// ("jog" when it starts, "jog_end" with the commanded position when every axis is at rest).
// Positions: stage frame, µm / rad, relative to the run's start (TickSample::desired).

#include <QObject>
#include <array>
#include <functional>

#include "mtp/base/Result.h"
#include "mtp/command/JogProfile.h"
#include "mtp/command/PathLimits.h"
#include "mtp/geometry/Pose2.h"
#include "mtp/runtime/RunSession.h"

namespace mtp {

class RunController;

/// Ramped, limit-checked, recorded jog of X, Y, θ.
class JogDriver : public QObject {
  Q_OBJECT
 public:
  /// Time to reach the jog speed from rest, s (a = speed / kRampS).
  static constexpr double kRampS = 0.2;
  /// A continuous jog stops this fraction of the travel limit short of it.
  static constexpr double kTravelMargin = 0.01;
  /// θ jog range, ±rad from the start (the profile has no θ travel limit).
  static constexpr double kThetaRangeRad = 0.1;

  explicit JogDriver(RunController* controller, QObject* parent = nullptr);

  /// Starts the hold run when jogging from idle (the main window resets its plots and starts it).
  void setHoldStarter(std::function<Status()> starter) { holdStarter_ = std::move(starter); }
  /// Jog speeds: X / Y µm/s (≤ the profile's safety.max_speed), θ mrad/s; error CommandErrc::BadJog.
  Status setSpeeds(double umS, double mradS);
  double speedUmS() const { return speedUmS_; }
  double thetaSpeedMradS() const { return thetaSpeedMradS_; }

  /// Continuous jog of `axis` towards its travel limit in direction `sign` until release().
  Status hold(Axis axis, int sign);
  /// Ends a continuous jog: the axis brakes to a stop.
  void release(Axis axis);
  /// Relative move (µm, rad for θ) from the commanded position.
  Status step(Axis axis, double delta);
  /// Absolute move of every axis (stage frame from the run's start: µm, µm, rad).
  Status goTo(const Pose2& target);
  /// Every axis brakes to a stop.
  void stopAll();

  /// A jog was sent and the loop has not reported every axis at rest yet.
  bool moving() const { return moving_; }
  /// Commanded goal pose (where the jog goes; the held command at rest).
  Pose2 command() const;
  /// The travel limits in use (the active run's, else the profile's).
  PathLimits limits() const;

 signals:
  void message(const QString& text);
  void movingChanged(bool moving);

 private:
  /// A loop that takes jogs (starting a hold run when none) and a commanded position synced to it.
  Status prepare();
  /// Ok when `target` is inside the travel limits; else the message names the axis and the limit.
  Status checkTarget(Axis axis, double target) const;
  JogLimits limitsOf(Axis axis) const;
  /// The held command of `axis` (newest drained tick).
  double held(Axis axis) const;
  /// Sends the goal of `axis` to the loop; false (and abort) when refused.
  bool send(Axis axis, double goal);
  void start(const std::string& what);
  /// After a drain: the jog has ended when the loop has taken every command and is at rest.
  void poll();
  void abort(const QString& why);

  RunController* controller_;
  std::function<Status()> holdStarter_;
  std::array<double, 3> goal_{0, 0, 0};          ///< commanded goal per axis (stage frame, µm / rad)
  std::array<bool, 3> known_{true, true, true};  ///< false after a release until at rest (the loop's stopping point)
  bool synced_ = false;
  bool moving_ = false;
  double speedUmS_ = 500;
  double thetaSpeedMradS_ = 5;
};

}  // namespace mtp
