// TrajectoryDigest: one bounded-memory pass over a trajectory run's ticks (see the header).
#include "mtp/widgets/TrajectoryDigest.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mtp {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double actualUm(const AxisTick& a) { return std::isfinite(a.true_um) ? a.true_um : a.measured_um; }

std::size_t strideFor(std::size_t expected, std::size_t kept) {
  return std::max<std::size_t>(1, expected / std::max<std::size_t>(1, kept));
}

}  // namespace

void TrajectoryDigest::Moments::add(double v) {
  if (!std::isfinite(v)) return;
  ++n;
  sum += v;
  sumSq += v * v;
  maxAbs = std::max(maxAbs, std::abs(v));
}
double TrajectoryDigest::Moments::mean() const { return n ? sum / static_cast<double>(n) : kNaN; }
double TrajectoryDigest::Moments::rms() const { return n ? std::sqrt(sumSq / static_cast<double>(n)) : kNaN; }
double TrajectoryDigest::Moments::maxAbsOrNaN() const { return n ? maxAbs : kNaN; }

TrajectoryDigest::TrajectoryDigest(const Options& options)
    : opt_(options),
      samples_(options.plotPoints, strideFor(options.expectedTicks, options.plotPoints)),
      velocity_(options.plotPoints, strideFor(options.expectedTicks, options.plotPoints)),
      predictorError_(options.plotPoints, strideFor(options.expectedTicks, options.plotPoints)),
      deviationStride_(strideFor(options.expectedTicks, options.deviationSamples)) {}

void TrajectoryDigest::add(const TickRecord& k) {
  const double ax = actualUm(k.x), ay = actualUm(k.y);
  const double dx = k.x.desired_um, dy = k.y.desired_um;
  if (ticks_ == 0) {
    firstT_ = k.t_s;
    truth_ = std::isfinite(k.x.true_um);
  }
  lastT_ = k.t_s;
  samples_.add({k.t_s, dx, dy, ax, ay, k.x.voltage_v, k.y.voltage_v});
  followX_.add(ax - dx);
  followY_.add(ay - dy);
  const double px = k.x.predictor_error_um, py = k.y.predictor_error_um;
  if (std::isfinite(px) && std::isfinite(py)) {
    predictorError_.add({k.t_s, px, py});
    predX_.add(px);
    predY_.add(py);
    predPlanarSumSq_ += px * px + py * py;
    ++predPlanarN_;
  }

  // Velocity at the tick halfWidth back, from the ticks ±halfWidth around it.
  recent_.push_back({k.t_s, dx, dy, ax, ay});
  if (recent_.size() > 2 * opt_.halfWidth + 1) recent_.pop_front();
  if (recent_.size() == 2 * opt_.halfWidth + 1) {
    const Recent& a = recent_.front();
    const Recent& b = recent_.back();
    const double dt = b.t - a.t;
    if (dt > 0) {
      velocity_.add(
          {recent_[opt_.halfWidth].t, (b.dx - a.dx) / dt, (b.dy - a.dy) / dt, (b.ax - a.ax) / dt, (b.ay - a.ay) / dt});
    }
  }

  // Desired polyline without repeated points; every deviationStride-th tick is measured against
  // it once its look-ahead has arrived.
  if (poly_.empty() || dx != poly_.back().x || dy != poly_.back().y) {
    poly_.push_back({dx, dy});
    ++polyCount_;
  }
  if (ticks_ % deviationStride_ == 0 && std::isfinite(ax) && std::isfinite(ay)) {
    pending_.push_back({polyCount_ - 1, {k.t_s, ax, ay, 0.0}});
  }
  ++ticks_;
  resolveReady(false);
}

void TrajectoryDigest::finish() { resolveReady(true); }

double TrajectoryDigest::distance(const Pending& p) const {
  const std::size_t last = polyCount_ - 1;
  const std::size_t k0 = std::max(polyBase_, p.poly > opt_.window ? p.poly - opt_.window : 0);
  const std::size_t k1 = std::min(last, p.poly + opt_.window);
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t k = k0; k <= k1; ++k) {
    const Point& a = poly_[k - polyBase_];
    if (k + 1 > last) {
      best = std::min(best, std::hypot(p.d.x_um - a.x, p.d.y_um - a.y));
      continue;
    }
    const Point& b = poly_[k + 1 - polyBase_];
    const double ux = b.x - a.x, uy = b.y - a.y;
    const double l2 = ux * ux + uy * uy;
    const double s = l2 > 0 ? std::clamp(((p.d.x_um - a.x) * ux + (p.d.y_um - a.y) * uy) / l2, 0.0, 1.0) : 0.0;
    best = std::min(best, std::hypot(p.d.x_um - a.x - s * ux, p.d.y_um - a.y - s * uy));
  }
  return best;
}

void TrajectoryDigest::resolveReady(bool all) {
  // A sample is ready when the polyline holds `window` points after its own plus the next one
  // (the segment from the last searched point).
  while (!pending_.empty() && (all || polyCount_ > pending_.front().poly + opt_.window + 1)) {
    Pending p = pending_.front();
    pending_.pop_front();
    p.d.dev_um = distance(p);
    if (std::isfinite(p.d.dev_um)) keepDeviation(p.d);
  }
  // Points before the oldest waiting sample's window are never searched again.
  const std::size_t oldest = pending_.empty() ? polyCount_ - 1 : pending_.front().poly;
  const std::size_t keepFrom = oldest > opt_.window ? oldest - opt_.window : 0;
  while (polyBase_ < keepFrom && poly_.size() > 1) {
    poly_.pop_front();
    ++polyBase_;
  }
}

void TrajectoryDigest::keepDeviation(const Deviation& d) {
  deviations_.push_back(d);
  if (deviations_.size() < 2 * std::max<std::size_t>(1, opt_.deviationSamples)) return;
  // Twice the samples wanted (the run is longer than its file said): keep every other one.
  std::size_t w = 0;
  for (std::size_t r = 0; r < deviations_.size(); r += 2) deviations_[w++] = deviations_[r];
  deviations_.resize(w);
  deviationStride_ *= 2;
}

double TrajectoryDigest::predictorPlanarRms() const {
  return predPlanarN_ ? std::sqrt(predPlanarSumSq_ / static_cast<double>(predPlanarN_)) : kNaN;
}

}  // namespace mtp
