#include "mtp/widgets/JogDriver.h"

#include <algorithm>
#include <cmath>

#include "mtp/command/CommandErrc.h"
#include "mtp/widgets/RunController.h"
#include "mtp/widgets/WorkbenchErrc.h"

namespace mtp {

namespace {

const char* axisName(Axis a) { return a == Axis::X ? "X" : a == Axis::Y ? "Y" : "θ"; }

/// "X 12.34 µm" / "θ 1.234 mrad".
std::string axisValue(Axis a, double v) {
  return QStringLiteral("%1 %2 %3")
      .arg(QString::fromUtf8(axisName(a)))
      .arg(a == Axis::Theta ? v * 1e3 : v, 0, 'f', a == Axis::Theta ? 3 : 2)
      .arg(a == Axis::Theta ? QStringLiteral("mrad") : QStringLiteral("µm"))
      .toStdString();
}

}  // namespace

JogDriver::JogDriver(RunController* controller, QObject* parent) : QObject(parent), controller_(controller) {
  timer_.setTimerType(Qt::PreciseTimer);
  timer_.setInterval(1000 / kStreamHz);
  connect(&timer_, &QTimer::timeout, this, &JogDriver::tick);
  // The commanded position is only known while the loop holds it: a run that moves its path, ends
  // or is e-stopped invalidates it (the next jog syncs again from the newest tick).
  connect(controller_, &RunController::progressChanged, this, [this](const RunProgress& p) {
    if (p.state == RunState::Running && !controller_->holdRun()) {
      if (moving()) abort(tr("jog ended: the run moves"));
      synced_ = false;
    }
  });
  connect(controller_, &RunController::runEnded, this, [this] {
    if (moving()) abort(tr("jog ended: the run ended"));
    synced_ = false;
  });
  connect(controller_, &RunController::eStopChanged, this, [this](bool latched) {
    if (latched && moving()) abort(tr("jog ended by the e-stop"));
    if (latched) synced_ = false;
  });
}

PathLimits JogDriver::limits() const {
  return controller_->hasSession() ? controller_->runConfig().safety.path : controller_->profileConfig().safety.path;
}

Status JogDriver::setSpeeds(double umS, double mradS) {
  if (!std::isfinite(umS) || umS <= 0 || !std::isfinite(mradS) || mradS <= 0)
    return Status::fail(CommandErrc::BadJog, "jog speeds must be finite and > 0");
  const double vmax = limits().maxSpeedUmS;
  if (umS > vmax)
    return Status::fail(CommandErrc::BadJog, QStringLiteral("jog speed %1 µm/s is above the profile's limit %2 µm/s "
                                                            "(safety.max_speed_um_s)")
                                                 .arg(umS, 0, 'f', 0)
                                                 .arg(vmax, 0, 'f', 0)
                                                 .toStdString());
  speedUmS_ = umS;
  thetaSpeedMradS_ = mradS;
  for (Axis a : {Axis::X, Axis::Y, Axis::Theta}) (void)axes_[static_cast<int>(a)].setLimits(limitsOf(a));
  return Ok{};
}

JogLimits JogDriver::limitsOf(Axis axis) const {
  if (axis == Axis::Theta) {
    const double v = thetaSpeedMradS_ * 1e-3;
    return {.speed = v, .accel = v / kRampS};
  }
  const PathLimits l = limits();
  const double v = std::min(speedUmS_, l.maxSpeedUmS);
  return {.speed = v, .accel = std::min(v / kRampS, l.maxAccelUmS2)};
}

Pose2 JogDriver::command() const { return Pose2{sent_[0], sent_[1], sent_[2]}; }

Status JogDriver::checkTarget(Axis axis, double target) const {
  if (!std::isfinite(target))
    return Status::fail(WorkbenchErrc::JogTravel, std::string("jog target of ") + axisName(axis) + " is not a number");
  const PathLimits l = limits();
  const double limit = axis == Axis::X ? l.travelXUm : axis == Axis::Y ? l.travelYUm : kThetaRangeRad;
  if (std::abs(target) <= limit) return Ok{};
  if (axis == Axis::Theta)
    return Status::fail(WorkbenchErrc::JogTravel,
                        "jog refused: " + axisValue(axis, target) + " is outside the jog range ±" +
                            QString::number(kThetaRangeRad * 1e3, 'f', 0).toStdString() + " mrad");
  return Status::fail(WorkbenchErrc::JogTravel,
                      "jog refused: " + axisValue(axis, target) + " is outside the travel limit ±" +
                          QString::number(limit, 'f', 0).toStdString() + " µm (safety.travel_" +
                          (axis == Axis::X ? "x" : "y") + "_um of the profile, from the run's start)");
}

Status JogDriver::prepare() {
  if (controller_->eStopLatched())
    return Status::fail(WorkbenchErrc::EStopLatched, "the e-stop is latched: reset it before jogging");
  if (!controller_->jogReady()) {
    if (controller_->active() && !controller_->holdRun())
      return Status::fail(WorkbenchErrc::RunActive, "jog is disabled while a run moves: pause it first");
    if (!holdStarter_)
      return Status::fail(WorkbenchErrc::NoSession, "no loop holds the stage: start a run and pause it");
    if (Status s = holdStarter_(); !s) return s;
    if (!controller_->jogReady())
      return Status::fail(WorkbenchErrc::NoSession,
                          "the hold run has not started yet (camera connecting?): jog again when it runs");
    for (auto& a : axes_) a.reset(0.0);
    sent_ = {0, 0, 0};
    synced_ = true;
  } else if (!synced_) {
    const Pose2 d = controller_->lastDesired();
    sent_ = {d.x, d.y, d.theta};
    for (int a = 0; a < 3; ++a) axes_[static_cast<std::size_t>(a)].reset(sent_[static_cast<std::size_t>(a)]);
    synced_ = true;
  }
  for (Axis a : {Axis::X, Axis::Y, Axis::Theta}) (void)axes_[static_cast<int>(a)].setLimits(limitsOf(a));
  return Ok{};
}

Status JogDriver::hold(Axis axis, int sign) {
  if (Status s = prepare(); !s) return s;
  const PathLimits l = limits();
  const double reach = axis == Axis::X   ? l.travelXUm * (1 - kTravelMargin)
                       : axis == Axis::Y ? l.travelYUm * (1 - kTravelMargin)
                                         : kThetaRangeRad;
  const double goal = (sign < 0 ? -1.0 : 1.0) * reach;
  JogProfile& p = axes_[static_cast<int>(axis)];
  if ((goal - p.position()) * (sign < 0 ? -1.0 : 1.0) <= 0)
    return Status::fail(WorkbenchErrc::JogTravel,
                        "jog refused: " + axisValue(axis, p.position()) + " is at the travel limit");
  p.moveTo(goal);
  const JogLimits jl = p.limits();
  start(QStringLiteral("%1%2 continuous at %3 from %4")
            .arg(QString::fromUtf8(axisName(axis)), sign < 0 ? QStringLiteral("−") : QStringLiteral("+"))
            .arg(axis == Axis::Theta ? QStringLiteral("%1 mrad/s").arg(jl.speed * 1e3, 0, 'f', 1)
                                     : QStringLiteral("%1 µm/s").arg(jl.speed, 0, 'f', 0))
            .arg(QString::fromStdString(axisValue(axis, p.position())))
            .toStdString());
  return Ok{};
}

void JogDriver::release(Axis axis) {
  if (moving()) axes_[static_cast<int>(axis)].stop();
}

Status JogDriver::step(Axis axis, double delta) {
  const auto i = static_cast<std::size_t>(axis);
  // Checked before a hold run is started for it: from the goal being streamed, the held command,
  // or the start of a new hold run.
  const Pose2 d = controller_->lastDesired();
  const double held[3] = {d.x, d.y, d.theta};
  const double from = synced_ ? axes_[i].goal() : controller_->jogReady() ? held[i] : 0.0;
  if (Status s = checkTarget(axis, from + delta); !s) return s;
  if (Status s = prepare(); !s) return s;
  JogProfile& p = axes_[i];
  const double target = p.goal() + delta;
  if (Status s = checkTarget(axis, target); !s) return s;
  p.moveTo(target);
  start(QStringLiteral("step %1 %2 to %3")
            .arg(QString::fromUtf8(axisName(axis)))
            .arg(axis == Axis::Theta ? QStringLiteral("%1 mrad").arg(delta * 1e3, 0, 'f', 3)
                                     : QStringLiteral("%1 µm").arg(delta, 0, 'f', 2))
            .arg(QString::fromStdString(axisValue(axis, target)))
            .toStdString());
  return Ok{};
}

Status JogDriver::goTo(const Pose2& target) {
  const double t[3] = {target.x, target.y, target.theta};
  for (Axis a : {Axis::X, Axis::Y, Axis::Theta})
    if (Status s = checkTarget(a, t[static_cast<int>(a)]); !s) return s;
  if (Status s = prepare(); !s) return s;
  for (int a = 0; a < 3; ++a) axes_[static_cast<std::size_t>(a)].moveTo(t[a]);
  start("go to " + axisValue(Axis::X, t[0]) + ", " + axisValue(Axis::Y, t[1]) + ", " + axisValue(Axis::Theta, t[2]) +
        " at " + QString::number(axes_[0].limits().speed, 'f', 0).toStdString() + " µm/s");
  return Ok{};
}

void JogDriver::stopAll() {
  if (!moving()) return;
  for (auto& a : axes_) a.stop();
}

void JogDriver::start(const std::string& what) {
  controller_->recordEvent("jog", what);
  emit message(QString::fromStdString(what));
  if (timer_.isActive()) return;
  clock_.start();
  lastNs_ = 0;
  timer_.start();
  emit movingChanged(true);
}

void JogDriver::tick() {
  const qint64 now = clock_.nsecsElapsed();
  const double dt = std::min(double(now - lastNs_) * 1e-9, kMaxStepS);
  lastNs_ = now;
  if (dt <= 0) return;
  bool rest = true;
  for (Axis a : {Axis::X, Axis::Y, Axis::Theta}) {
    const auto i = static_cast<std::size_t>(a);
    JogProfile& p = axes_[i];
    if (p.done()) continue;
    const double pos = p.advance(dt);
    const double d = pos - sent_[i];
    if (d != 0) {
      if (Status s = controller_->jog(a, d); !s) {
        abort(QString::fromStdString(s.error().message));
        return;
      }
      sent_[i] = pos;
    }
    rest = rest && p.done();
  }
  if (!rest) return;
  timer_.stop();
  const std::string at =
      axisValue(Axis::X, sent_[0]) + ", " + axisValue(Axis::Y, sent_[1]) + ", " + axisValue(Axis::Theta, sent_[2]);
  controller_->recordEvent("jog_end", "at " + at);
  emit message(tr("jog done: at %1").arg(QString::fromStdString(at)));
  emit movingChanged(false);
}

void JogDriver::abort(const QString& why) {
  timer_.stop();
  for (std::size_t i = 0; i < 3; ++i) axes_[i].reset(sent_[i]);
  synced_ = false;
  controller_->recordEvent("jog_end", "aborted: " + why.toStdString());
  emit message(why);
  emit movingChanged(false);
}

}  // namespace mtp
