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
  connect(controller_, &RunController::drained, this, &JogDriver::poll);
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
  if (controller_->jogReady())  // a jog in progress goes on at the new speed
    for (Axis a : {Axis::X, Axis::Y, Axis::Theta}) (void)controller_->setJogLimits(a, limitsOf(a));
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

Pose2 JogDriver::command() const { return Pose2{goal_[0], goal_[1], goal_[2]}; }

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
    goal_ = {0, 0, 0};  // the hold run holds the start
    known_ = {true, true, true};
    synced_ = true;
  } else if (!synced_) {
    const Pose2 d = controller_->lastDesired();
    goal_ = {d.x, d.y, d.theta};
    known_ = {true, true, true};
    synced_ = true;
  }
  for (Axis a : {Axis::X, Axis::Y, Axis::Theta})
    if (Status s = controller_->setJogLimits(a, limitsOf(a)); !s) return s;
  return Ok{};
}

Status JogDriver::hold(Axis axis, int sign) {
  if (Status s = prepare(); !s) return s;
  const PathLimits l = limits();
  const double reach = axis == Axis::X   ? l.travelXUm * (1 - kTravelMargin)
                       : axis == Axis::Y ? l.travelYUm * (1 - kTravelMargin)
                                         : kThetaRangeRad;
  const double goal = (sign < 0 ? -1.0 : 1.0) * reach;
  const auto i = static_cast<std::size_t>(axis);
  const double from = known_[i] ? goal_[i] : held(axis);
  if ((goal - from) * (sign < 0 ? -1.0 : 1.0) <= 0)
    return Status::fail(WorkbenchErrc::JogTravel, "jog refused: " + axisValue(axis, from) + " is at the travel limit");
  if (!send(axis, goal)) return Status::fail(WorkbenchErrc::JogRefused, "the loop refused the jog");
  const JogLimits jl = limitsOf(axis);
  start(QStringLiteral("%1%2 continuous at %3 from %4")
            .arg(QString::fromUtf8(axisName(axis)), sign < 0 ? QStringLiteral("−") : QStringLiteral("+"))
            .arg(axis == Axis::Theta ? QStringLiteral("%1 mrad/s").arg(jl.speed * 1e3, 0, 'f', 1)
                                     : QStringLiteral("%1 µm/s").arg(jl.speed, 0, 'f', 0))
            .arg(QString::fromStdString(axisValue(axis, from)))
            .toStdString());
  return Ok{};
}

void JogDriver::release(Axis axis) {
  if (!moving()) return;
  controller_->jogStop(axis);  // brakes at a: the loop's stopping point becomes the goal
  known_[static_cast<std::size_t>(axis)] = false;
}

double JogDriver::held(Axis axis) const {
  const Pose2 d = controller_->lastDesired();
  return axis == Axis::X ? d.x : axis == Axis::Y ? d.y : d.theta;
}

Status JogDriver::step(Axis axis, double delta) {
  const auto i = static_cast<std::size_t>(axis);
  // Checked before a hold run is started for it: from the goal being streamed, the held command,
  // or the start of a new hold run.
  const double from = synced_ && known_[i] ? goal_[i] : controller_->jogReady() ? held(axis) : 0.0;
  if (Status s = checkTarget(axis, from + delta); !s) return s;
  if (Status s = prepare(); !s) return s;
  const double target = (known_[i] ? goal_[i] : held(axis)) + delta;
  if (Status s = checkTarget(axis, target); !s) return s;
  if (!send(axis, target)) return Status::fail(WorkbenchErrc::JogRefused, "the loop refused the jog");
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
  for (Axis a : {Axis::X, Axis::Y, Axis::Theta})
    if (!send(a, t[static_cast<int>(a)])) return Status::fail(WorkbenchErrc::JogRefused, "the loop refused the jog");
  start("go to " + axisValue(Axis::X, t[0]) + ", " + axisValue(Axis::Y, t[1]) + ", " + axisValue(Axis::Theta, t[2]) +
        " at " + QString::number(limitsOf(Axis::X).speed, 'f', 0).toStdString() + " µm/s");
  return Ok{};
}

void JogDriver::stopAll() {
  if (!moving()) return;
  for (Axis a : {Axis::X, Axis::Y, Axis::Theta}) release(a);
}

bool JogDriver::send(Axis axis, double goal) {
  if (Status s = controller_->jogTo(axis, goal); !s) {
    abort(QString::fromStdString(s.error().message));
    return false;
  }
  goal_[static_cast<std::size_t>(axis)] = goal;
  known_[static_cast<std::size_t>(axis)] = true;
  return true;
}

void JogDriver::start(const std::string& what) {
  controller_->recordEvent("jog", what);
  emit message(QString::fromStdString(what));
  if (moving_) return;
  moving_ = true;
  emit movingChanged(true);
}

void JogDriver::poll() {
  if (!moving_ || controller_->jogBusy()) return;
  moving_ = false;
  const Pose2 d = controller_->lastDesired();
  goal_ = {d.x, d.y, d.theta};  // at rest: the goal is where the command is (a release's stop included)
  known_ = {true, true, true};
  const std::string at =
      axisValue(Axis::X, goal_[0]) + ", " + axisValue(Axis::Y, goal_[1]) + ", " + axisValue(Axis::Theta, goal_[2]);
  controller_->recordEvent("jog_end", "at " + at);
  emit message(tr("jog done: at %1").arg(QString::fromStdString(at)));
  emit movingChanged(false);
}

void JogDriver::abort(const QString& why) {
  const bool was = moving_;
  moving_ = false;
  synced_ = false;
  controller_->recordEvent("jog_end", "aborted: " + why.toStdString());
  emit message(why);
  if (was) emit movingChanged(false);
}

}  // namespace mtp
