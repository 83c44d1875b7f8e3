#include "mtp/command/HostProtocol.h"

#include <algorithm>
#include <cmath>

namespace mtp {

HostProtocol::HostProtocol(const HostProtocolParams& params)
    : params_(params),
      splitter_(params.lcd, 0.0),
      maxCodeX_(maxOffsetCodeX(params.lcd, params.code)),
      maxCodeY_(maxOffsetCodeY(params.lcd, params.code)) {
  shown_.placement = params.start;
}

Eigen::Vector2d HostProtocol::commandAt(const HostSlotInput& in, double tau) const {
  const PathPoint p = in.path->sample(tau);
  return Eigen::Vector2d(p.xUm, p.yUm) + in.jogUm;
}

double HostProtocol::lookAhead(const HostSlotInput& in, double pathT, double maxS) const {
  const Eigen::Vector2d c0 = splitter_.toLcd(commandAt(in, pathT));
  double l = maxS;
  for (int i = 0; i < 30 && l > 1e-6; ++i) {
    const Eigen::Vector2d d = splitter_.toLcd(commandAt(in, pathT + l)) - c0;
    if (std::abs(d.x()) <= splitter_.stepXUm() && std::abs(d.y()) <= splitter_.stepYUm()) break;
    l *= 0.5;
  }
  return std::max(l, 0.0);
}

bool HostProtocol::slot(std::int64_t tNs, const HostSlotInput& in, double& pathT) {
  const double T = in.path->durationS();
  const double slotS = params_.slotPeriodS;
  if (params_.protocol == CommandProtocol::Hybrid) {
    const double l = lookAhead(in, pathT, std::min(0.5 * slotS, T - pathT));
    return show(splitter_.split(commandAt(in, std::max(0.0, pathT + l))), {0, 0}, tNs);
  }
  // Digital code: advance by one slot unless the loop is still far from the last command.
  const double e = std::hypot(digitalCmd_.x() - in.loopPositionUm.x(), digitalCmd_.y() - in.loopPositionUm.y());
  const bool waiting = in.waitForLoop && e > 0.5 * splitter_.stepXUm();
  double next = pathT;
  if (!waiting && in.running) next = std::min(T, pathT + lookAhead(in, pathT, std::min(slotS, T - pathT)));
  const Eigen::Vector2d cmd = commandAt(in, next);
  digitalVel_ = (cmd - digitalCmd_) / slotS;
  digitalCmd_ = cmd;
  pathT = next;
  const CommandSplit s = splitter_.split(cmd);
  // Quantise the offset to the code step (what the code can carry), offset = −fine ∈ [0, step).
  const double q = params_.code.stepUm;
  Eigen::Vector2d off(std::round(-s.fineUm.x() / q) * q, std::round(-s.fineUm.y() / q) * q);
  CommandSplit adj = s;
  if (off.x() > maxCodeX_ * q) {
    off.x() = 0;
    adj.stripeSteps -= 1;
    adj.targetUm.x() -= splitter_.stepXUm();
  }
  if (off.y() > maxCodeY_ * q) {
    off.y() = 0;
    adj.rowSteps -= 1;
    adj.targetUm.y() -= splitter_.stepYUm();
  }
  adj.fineUm = adj.commandLcdUm - adj.targetUm;
  return show(adj, off, tNs);
}

bool HostProtocol::reissue(const HostSlotInput& in, double pathT) {
  if (params_.protocol != CommandProtocol::Hybrid) return false;
  return show(splitter_.split(commandAt(in, pathT)), {0, 0}, shown_.shownNs);
}

void HostProtocol::jogDigital(int axis, double deltaUm) {
  if (params_.protocol == CommandProtocol::DigitalCode && (axis == 0 || axis == 1)) digitalCmd_[axis] += deltaUm;
}

bool HostProtocol::show(const CommandSplit& split, const Eigen::Vector2d& offset, std::int64_t tNs) {
  TargetPlacement pl = params_.start;
  pl.stripeIndex += split.stripeSteps;
  pl.rowIndex += split.rowSteps;
  pl.codeOffsetXUm = offset.x();
  pl.codeOffsetYUm = offset.y();
  if (pl == shown_.placement) return false;
  const Eigen::Vector2d jump = (split.targetUm - offset) - (targetUm_ - offsetUm_);
  shown_.placement = pl;
  shown_.sequence++;
  shown_.shownNs = tNs;
  if (params_.protocol == CommandProtocol::DigitalCode) {
    // The code words the offset stands for (quantised and within [0, max] by slot(); the drawn
    // bits are the rasterizer's business: encodeOffset() would allocate them here).
    const double q = params_.code.stepUm;
    const long cx = std::lround(offset.x() / q), cy = std::lround(offset.y() / q);
    shown_.codeX = cx >= 0 && cx <= maxCodeX_ ? static_cast<int>(cx) : -1;
    shown_.codeY = cy >= 0 && cy <= maxCodeY_ ? static_cast<int>(cy) : -1;
  }
  targetUm_ = split.targetUm;
  offsetUm_ = offset;
  // Eq. 6.11: the model of x̄ is re-initialised with the target; the predictor integrates the
  // axis position, so the re-initialisation is this shift of the target term.
  cumShift_ += jump;
  return true;
}

}  // namespace mtp
