// One servo axis: saturation, friction with stiction, exact discrete motor, quantized encoder.
#include "mtp/control/AxisPlant.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace mtp {

AxisPlant::AxisPlant(const AxisPlantParams& params) : params_(params) {
  if (!(params.dtS > 0) || !std::isfinite(params.dtS)) throw std::invalid_argument("AxisPlant: dtS must be > 0");
  if (!(params.encoder.countsPerRev > 0)) throw std::invalid_argument("AxisPlant: encoder.countsPerRev must be > 0");
  ss_ = discretize(params.model, params.dtS);
}

void AxisPlant::reset(double angleRad) {
  x_ << angleRad, 0.0;
  appliedV_ = 0.0;
  saturated_ = false;
  stuck_ = true;
}

double AxisPlant::step(double volts) {
  if (!std::isfinite(volts)) volts = 0.0;  // a broken command drives nothing
  const double lim = params_.saturationV;
  const double v = std::clamp(volts, -lim, lim);
  saturated_ = std::abs(volts) > lim;
  appliedV_ = v;
  const FrictionParams& f = params_.friction;
  if (!f.enabled) {
    x_ = ss_.a * x_ + ss_.b * v;
    stuck_ = false;
    return position();
  }
  if (stuck_) {
    if (std::abs(v) <= f.breakawayV) {
      x_(1) = 0.0;
      return position();
    }
    stuck_ = false;  // breaks away: friction at its static level, in the direction of the drive
    x_ = ss_.a * x_ + ss_.b * (v - std::copysign(f.breakawayV, v));
    return position();
  }
  const double omega = x_(1);
  Eigen::Vector2d next = ss_.a * x_ + ss_.b * (v - frictionVolts(f, omega));
  // Friction cannot reverse the motion: if the velocity changed sign (or reached 0) and the drive
  // cannot overcome static friction, the axis sticks.
  if ((next(1) == 0.0 || (next(1) > 0) != (omega > 0)) && std::abs(v) <= f.breakawayV) {
    next(1) = 0.0;
    stuck_ = true;
  }
  x_ = next;
  return position();
}

std::int64_t AxisPlant::encoderCounts() const {
  return static_cast<std::int64_t>(std::floor(x_(0) * params_.encoder.countsPerRev / (2.0 * std::numbers::pi)));
}

double AxisPlant::encoderAngleRad() const {
  return static_cast<double>(encoderCounts()) * 2.0 * std::numbers::pi / params_.encoder.countsPerRev;
}

}  // namespace mtp
