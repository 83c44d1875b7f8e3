// Iso2302DwellFinder: the dwells of one axis in the tick stream (see Iso2302DwellFinder.h).
#include "mtp/runtime/Iso2302DwellFinder.h"

namespace mtp {

Iso2302DwellFinder::Iso2302DwellFinder(int axis, std::size_t minTicks) : axis_(axis), minTicks_(minTicks) {}

void Iso2302DwellFinder::onTick(const TickSample& t) {
  const double d = axis_ == 0 ? t.desired.x : t.desired.y;
  if (!vision_.empty() && d != position_) close();
  if (!vision_.empty() && !(t.target == target_)) {
    if (vision_.size() - segmentStart_ > bestEnd_ - bestStart_) {
      bestStart_ = segmentStart_;
      bestEnd_ = vision_.size();
    }
    segmentStart_ = vision_.size();
  }
  position_ = d;
  target_ = t.target;
  vision_.push_back(axis_ == 0 ? t.reference.x - t.measured.x : t.reference.y - t.measured.y);
  truth_.push_back(axis_ == 0 ? t.truth.x - t.desired.x : t.truth.y - t.desired.y);
}

const std::vector<Iso2302Dwell>& Iso2302DwellFinder::finish() {
  if (!vision_.empty()) close();
  return dwells_;
}

void Iso2302DwellFinder::close() {
  if (vision_.size() - segmentStart_ > bestEnd_ - bestStart_) {
    bestStart_ = segmentStart_;
    bestEnd_ = vision_.size();
  }
  if (bestEnd_ - bestStart_ >= minTicks_ && bestEnd_ > bestStart_) {
    Iso2302Dwell w;
    w.positionUm = position_;
    const std::size_t from = bestStart_ + (bestEnd_ - bestStart_) / 2;
    for (std::size_t k = from; k < bestEnd_; ++k) {
      w.visionUm += vision_[k];
      w.truthUm += truth_[k];
    }
    w.ticks = bestEnd_ - from;
    w.visionUm /= static_cast<double>(w.ticks);
    w.truthUm /= static_cast<double>(w.ticks);
    dwells_.push_back(w);
  }
  vision_.clear();
  truth_.clear();
  segmentStart_ = bestStart_ = bestEnd_ = 0;
}

}  // namespace mtp
