#include "mtp/hw/DeviceClockMapping.h"

#include <algorithm>
#include <cmath>

namespace mtp {

DeviceClockMapping::DeviceClockMapping(Options options) : opt_(options) {
  if (opt_.windowNs <= 0) opt_.windowNs = 1;
}

void DeviceClockMapping::addArrival(std::int64_t deviceNs, std::int64_t hostArrivalNs) {
  if (based_ && count_ > 0 && deviceNs <= lastDeviceNs_) {
    // The device clock went backwards (reset, wrap) or repeated: the old points describe
    // another clock.
    count_ = head_ = hullSize_ = 0;
    based_ = false;
    ++restarts_;
  }
  if (!based_) {
    baseDeviceNs_ = deviceNs;
    baseOffsetNs_ = hostArrivalNs - deviceNs;
    based_ = true;
  }
  lastDeviceNs_ = deviceNs;
  lastArrivalNs_ = hostArrivalNs;
  const Point p{static_cast<double>(deviceNs - baseDeviceNs_),
                static_cast<double>((hostArrivalNs - deviceNs) - baseOffsetNs_)};
  while (count_ > 0 && (count_ == kCapacity || at(0).d < p.d - static_cast<double>(opt_.windowNs))) {
    head_ = (head_ + 1) % kCapacity;
    --count_;
  }
  ring_[(head_ + count_) % kCapacity] = p;
  ++count_;
  rebuild();
}

void DeviceClockMapping::rebuild() {
  // Lower convex hull, monotone chain (the points are in increasing d).
  hullSize_ = 0;
  for (std::size_t i = 0; i < count_; ++i) {
    const Point& c = at(i);
    while (hullSize_ >= 2) {
      const Point& a = at(hull_[hullSize_ - 2]);
      const Point& b = at(hull_[hullSize_ - 1]);
      const double cross = (b.d - a.d) * (c.o - a.o) - (b.o - a.o) * (c.d - a.d);
      if (cross > 0) break;  // a → b → c turns left: b stays on the lower hull
      --hullSize_;
    }
    hull_[hullSize_++] = i;
  }
  double sum = 0;
  for (std::size_t i = 0; i < count_; ++i) sum += at(i).d;
  meanD_ = sum / static_cast<double>(count_);
  halfSpan_ = std::max(1.0, 0.5 * (at(count_ - 1).d - at(0).d));
  // The slope: between the lowest points (against the current slope) of the window's older and
  // newer halves, twice — a baseline of about half the window, where a single hull edge over the
  // mean may be short and its slope mostly the delay of its two ends. Held within ±smax
  // (o = L − ρ/(1+ρ)·d). The line is then the supporting line of that slope: below every point,
  // touching the lowest (the bounded linear programme's optimum for a fixed slope).
  const double smax = std::abs(opt_.maxDriftPpm) * 1e-6;
  double s = std::clamp(slope_, -smax, smax);
  const double split = 0.5 * (at(0).d + at(count_ - 1).d);
  for (int pass = 0; pass < 2 && count_ >= 2; ++pass) {
    std::size_t a = 0, b = count_ - 1;
    double va = 1e300, vb = 1e300;
    for (std::size_t i = 0; i < count_; ++i) {
      const double v = at(i).o - s * at(i).d;
      if (at(i).d < split) {
        if (v < va) va = v, a = i;
      } else if (v < vb) {
        vb = v, b = i;
      }
    }
    if (va < 1e300 && vb < 1e300 && at(b).d > at(a).d)
      s = std::clamp((at(b).o - at(a).o) / (at(b).d - at(a).d), -smax, smax);
  }
  slope_ = s;
  intercept_ = 1e300;
  for (std::size_t k = 0; k < hullSize_; ++k) intercept_ = std::min(intercept_, at(hull_[k]).o - s * at(hull_[k]).d);
  if (count_ < 3) {
    gap_ = 1e9;
    return;
  }
  for (std::size_t i = 0; i < count_; ++i) scratch_[i] = std::max(0.0, at(i).o - (intercept_ + slope_ * at(i).d));
  const std::size_t q = std::min(count_ - 1, static_cast<std::size_t>(2 + 0.02 * static_cast<double>(count_)));
  std::nth_element(scratch_.begin(), scratch_.begin() + static_cast<std::ptrdiff_t>(q),
                   scratch_.begin() + static_cast<std::ptrdiff_t>(count_));
  gap_ = scratch_[q];
}

std::int64_t DeviceClockMapping::hostTimeNs(std::int64_t deviceNs) const {
  if (count_ == 0) return deviceNs + baseOffsetNs_ - opt_.fixedDelayNs;
  const double d = static_cast<double>(deviceNs - baseDeviceNs_);
  const double line = intercept_ + slope_ * d;
  return deviceNs + baseOffsetNs_ + static_cast<std::int64_t>(std::llround(line)) - opt_.fixedDelayNs;
}

std::int64_t DeviceClockMapping::midExposureNs(std::int64_t deviceNs, std::int64_t exposureNs,
                                               TimestampMark mark) const {
  const std::int64_t half = exposureNs / 2;
  return hostTimeNs(deviceNs) + (mark == TimestampMark::ExposureStart ? half : -half);
}

std::int64_t DeviceClockMapping::estimatedErrorNs(std::int64_t deviceNs) const {
  if (count_ < 3) return 1'000'000'000;
  const double d = static_cast<double>(deviceNs - baseDeviceNs_);
  const double e = gap_ * (1.0 + std::abs(d - meanD_) / halfSpan_);
  return static_cast<std::int64_t>(std::min(1e9, std::ceil(e)));
}

}  // namespace mtp
