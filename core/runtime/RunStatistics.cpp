#include "mtp/runtime/RunStatistics.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mtp {
namespace {
constexpr double kDeviationWindowS = 2.0;  // the path around τ where the deviation is sought
constexpr double kStillUmPerS = 1.0;       // e-stop: "stopped" below this speed on X/Y (µm/s) …
constexpr double kStillRadPerS = 1e-6;     // … and θ (rad/s)
}  // namespace

RunStatistics::RunStatistics(const PathPlan* path, double dtS) : path_(path), dtS_(dtS) {
  const double T = path_->durationS();
  meanPathSpeed_ = T > 0 ? path_->lengthUm() / T : 0.0;
}

void RunStatistics::addTick(std::int64_t tNs, const Pose2& pose, const Pose2& jog, double pathT, bool running,
                            bool finished) {
  const double devUm = path_->distanceNearUm(pose.x - jog.x, pose.y - jog.y, pathT, kDeviationWindowS);
  if (!finished && pathT < path_->durationS()) {
    maxDev_ = std::max(maxDev_, devUm);
    sumDev2_ += devUm * devUm;
    ++devN_;
  } else if (!finished) {
    settleDev_ = std::max(settleDev_, devUm);
  }
  const double vx = havePrev_ ? (pose.x - prev_.x) / dtS_ : 0.0;
  const double vy = havePrev_ ? (pose.y - prev_.y) / dtS_ : 0.0;
  const double vt = havePrev_ ? (pose.theta - prev_.theta) / dtS_ : 0.0;
  if (eStop_) {
    if (std::abs(vx) >= kStillUmPerS || std::abs(vy) >= kStillUmPerS || std::abs(vt) >= kStillRadPerS)
      lastMovingNs_ = tNs;
    eStopTravelUm_ = std::hypot(pose.x - eStopPose_.x, pose.y - eStopPose_.y);
  }
  // Velocity stops while the path is in progress (speed < 5 % of the mean path speed), only where
  // the plan itself moves (> 20 % of its mean speed): the plan's own slow turns are not stops.
  speedFilt_ += (std::hypot(vx, vy) - speedFilt_) * 0.1;
  prev_ = pose;
  havePrev_ = true;
  const double T = path_->durationS();
  const PathPoint pa = path_->sample(pathT), pb = path_->sample(pathT + 0.01);
  const double planSpeed = std::hypot(pb.xUm - pa.xUm, pb.yUm - pa.yUm) / 0.01;
  if (pathT > 0 && pathT < T && running && planSpeed > 0.2 * meanPathSpeed_) {
    if (moving_ && speedFilt_ < 0.05 * meanPathSpeed_) {
      ++velocityStops_;
      moving_ = false;
    } else if (!moving_ && speedFilt_ > 0.1 * meanPathSpeed_) {
      moving_ = true;
    }
  }
}

void RunStatistics::addPredictorError(double exUm, double eyUm) {
  sumPe2_ += exUm * exUm + eyUm * eyUm;
  ++peN_;
}

void RunStatistics::countDelivered(bool codeRead, bool parityError) {
  ++framesDelivered_;
  if (codeRead) ++codes_;
  if (parityError) ++parityErrors_;
}

void RunStatistics::noteEStop(std::int64_t tNs, const Pose2& pose) {
  if (eStop_) return;
  eStop_ = true;
  eStopNs_ = tNs;
  eStopPose_ = pose;
  lastMovingNs_ = tNs;
}

void RunStatistics::fill(RunSummary& s, double elapsedS, double completionS) const {
  s.maxDevUm = maxDev_;
  s.settleDevUm = settleDev_;
  s.rmsDevUm = devN_ ? std::sqrt(sumDev2_ / static_cast<double>(devN_)) : 0.0;
  s.fTpHz = static_cast<double>(targetChanges_) / std::max(completionS, 1e-9);
  s.fVbHz = static_cast<double>(framesDelivered_) / std::max(elapsedS, 1e-9);
  s.predictorErrorRmsUm =
      peN_ ? std::sqrt(sumPe2_ / static_cast<double>(peN_)) : std::numeric_limits<double>::quiet_NaN();
  s.velocityStops = velocityStops_;
  s.frames = framesDelivered_;
  s.codesDecoded = codes_;
  s.parityErrors = parityErrors_;
  if (lateness_.count() > 0) {
    s.jitterMedianUs = lateness_.quantileUs(0.5);
    s.jitterP99Us = lateness_.quantileUs(0.99);
    s.jitterMaxUs = lateness_.maxUs();
  }
  s.missedTicks = missedTicks_;
  s.eStopped = eStop_;
  if (eStop_) {
    s.eStopStopMs = static_cast<double>(lastMovingNs_ - eStopNs_) * 1e-6;
    s.eStopTravelUm = eStopTravelUm_;
  }
}

}  // namespace mtp
