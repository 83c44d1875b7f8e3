#pragma once
// Streams ramped jogs to the loop (GUI thread). Each axis follows a JogProfile (core/command:
// trapezoidal velocity, acceleration a = speed / kRampS), advanced kStreamHz times a second on a
// precise timer; the position increments reach the loop through RunController::jog(). A late timer
// advances the profile by at most kMaxStepS, so a busy GUI slows a jog down and never sends a
// larger step (each increment ≤ speed · kMaxStepS).
//
// Works when idle: without a loop holding the stage it first starts a hold run (the hook
// setHoldStarter(); RunController::startHold()). Refuses, with a message naming the limit, a
// target outside the profile's travel limits (safety.travel_x_um / travel_y_um, relative to the
// run's start) or θ outside ±kThetaRangeRad (the profile has no θ travel); a continuous jog stops
// kTravelMargin of the travel short of the limit. Every jog is recorded in the run's events
// ("jog" when it starts, "jog_end" with the commanded position when every axis is at rest).
// Positions: stage frame, µm / rad, relative to the run's start (TickSample::desired).

#include <QElapsedTimer>
#include <QObject>
#include <QTimer>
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
  static constexpr int kStreamHz = 200;
  /// Longest profile advance per timer tick, s (a late tick beyond it slows the jog down).
  static constexpr double kMaxStepS = 0.02;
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

  bool moving() const { return timer_.isActive(); }
  /// Commanded pose as streamed so far.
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
  void start(const std::string& what);
  void tick();
  void abort(const QString& why);

  RunController* controller_;
  std::function<Status()> holdStarter_;
  std::array<JogProfile, 3> axes_;
  std::array<double, 3> sent_{0, 0, 0};
  bool synced_ = false;
  double speedUmS_ = 500;
  double thetaSpeedMradS_ = 5;
  QTimer timer_;
  QElapsedTimer clock_;
  qint64 lastNs_ = 0;
};

}  // namespace mtp
