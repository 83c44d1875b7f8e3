#include "mtp/runtime/VisionRole.h"

#include <algorithm>
#include <cmath>

namespace mtp {

VisionRole::VisionRole(const RunConfig& config, double dtS, std::unique_ptr<VisionWorker> worker)
    : config_(config), ideal_(config.vision == VisionMode::Ideal), worker_(std::move(worker)) {
  // Ideal vision (Fig 6.15): the measurement at the control rate with no delay.
  latencyS_ = ideal_ ? 0.0 : config.latencyS;
  latencyNs_ = static_cast<std::int64_t>(std::llround(latencyS_ * 1e9));
  double periodS = ideal_ ? dtS : 1.0 / config.visionHz;
  if (!ideal_ && config.threading == VisionThreading::SingleLifo) periodS = std::max(periodS, config.latencyS);
  exposurePeriodNs_ = std::max<std::int64_t>(1, static_cast<std::int64_t>(std::llround(periodS * 1e9)));
}

std::optional<int> pickShownShift(const Eigen::Vector2d& measuredUm, const Eigen::Vector2d& predictedUm,
                                  const Eigen::Vector2d& before, const Eigen::Vector2d& after) {
  const double jump = (after - before).norm();
  if (!(jump > 0)) return std::nullopt;
  const double dBefore = (before - measuredUm - predictedUm).norm();
  const double dAfter = (after - measuredUm - predictedUm).norm();
  if (dBefore < 0.25 * jump) return 0;  // then dAfter > 0.75 · jump (triangle inequality)
  if (dAfter < 0.25 * jump) return 1;
  return std::nullopt;
}

bool VisionRole::expose(std::int64_t tNs, double runTimeS) {
  if (!ideal_ && tNs < nextExposureNs_) return false;
  nextExposureNs_ = tNs + exposurePeriodNs_;
  const FrameJob job{tNs, frameIndex_++, runTimeS};
  if (worker_) {
    FrameSample f = worker_->process(job);
    f.readyNs = tNs + latencyNs_;
    pending_.push(f);
  } else {
    (void)jobs_.tryPush(job);  // a full queue counts the drop (droppedJobs)
  }
  return true;
}

void VisionRole::observeExposure(std::int64_t midNs, std::int64_t halfWindowNs) {
  gridHalfWindowNs_ = halfWindowNs;
  if (gridMidNs_ > 0 && midNs > gridMidNs_) {
    const double d = static_cast<double>(midNs - gridMidNs_);
    if (gridPeriodNs_ <= 0 || d < 0.75 * gridPeriodNs_) {
      gridPeriodNs_ = d;  // a shorter spacing: the previous one was a multiple of the period
    } else {
      const double k = std::max(1.0, std::round(d / gridPeriodNs_));
      gridPeriodNs_ += (d / k - gridPeriodNs_) / 8.0;  // eq. VR-1
    }
  }
  gridMidNs_ = std::max(gridMidNs_, midNs);
}

bool VisionRole::inExposureWindow(std::int64_t tNs) const {
  const double p = gridPeriodNs_;
  const double w = static_cast<double>(gridHalfWindowNs_);
  if (!(p > 0) || 2.0 * w > 0.8 * p) return false;
  double phase = std::fmod(static_cast<double>(tNs - gridMidNs_), p);
  if (phase < 0) phase += p;
  return std::min(phase, p - phase) <= w;
}

void VisionRole::Pending::push(const FrameSample& f) {
  if (size == kCapacity) {
    ++dropped;
    return;
  }
  items[(head + size) % kCapacity] = f;
  ++size;
}

bool VisionRole::Pending::peekReady(std::int64_t tNs, FrameSample& out) {
  if (size == 0 || items[head].readyNs > tNs) return false;
  out = items[head];
  head = (head + 1) % kCapacity;
  --size;
  return true;
}

}  // namespace mtp
