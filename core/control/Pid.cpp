// Parallel-form PID with derivative filter, anti-windup and output saturation.
#include "mtp/control/Pid.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace mtp {

PidParams PidParams::fromStandardMinutes(double kc, double tiMin, double tdMin, double dtS) {
  PidParams p;
  p.kp = kc;
  p.ki = tiMin > 0 ? kc / (tiMin * 60.0) : 0.0;
  p.kd = kc * tdMin * 60.0;
  p.dtS = dtS;
  return p;
}

Pid::Pid(const PidParams& params) : params_(params) {
  if (!(params.dtS > 0) || !std::isfinite(params.dtS)) throw std::invalid_argument("Pid: dtS must be > 0");
  if (!(params.outputLimitV > 0)) throw std::invalid_argument("Pid: outputLimitV must be > 0");
}

void Pid::reset() {
  integralV_ = derivativeV_ = lastError_ = output_ = 0.0;
  hasLast_ = saturated_ = false;
}

double Pid::step(double error) {
  if (!std::isfinite(error)) return output_;  // no usable error this tick: hold the last output
  const PidParams& p = params_;
  const double h = p.dtS;

  // Derivative of the error, backward difference, first-order low-pass (τ_f): d_n = d_{n−1} + h/(τ_f + h)·(raw −
  // d_{n−1}).
  const double raw = hasLast_ ? p.kd * (error - lastError_) / h : 0.0;
  derivativeV_ =
      p.derivativeFilterTauS > 0 ? derivativeV_ + h / (p.derivativeFilterTauS + h) * (raw - derivativeV_) : raw;
  lastError_ = error;
  hasLast_ = true;

  // Integral: cleared while |e| > reset threshold; frozen while the output is saturated in the
  // direction the error would push it (conditional integration); clamped to ±integratorLimitV.
  if (p.resetThreshold > 0 && std::abs(error) > p.resetThreshold) {
    integralV_ = 0.0;
  } else if (!(saturated_ && error * output_ > 0)) {
    integralV_ = std::clamp(integralV_ + p.ki * error * h, -p.integratorLimitV, p.integratorLimitV);
  }

  const double u = p.kp * error + integralV_ + derivativeV_;
  output_ = std::clamp(u, -p.outputLimitV, p.outputLimitV);
  saturated_ = output_ != u;
  return output_;
}

}  // namespace mtp
