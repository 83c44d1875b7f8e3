// Parallel-form PID with derivative filter, anti-windup and output saturation.
#include "mtp/control/Pid.h"
#include "mtp/control/ControlErrc.h"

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

Status PidParams::validate() const {
  auto bad = [](const char* field, const char* rule) {
    return Status::fail(ControlErrc::BadPid, std::string("PID ") + field + " must be " + rule);
  };
  auto finite = [](double v) { return std::isfinite(v); };
  if (!(dtS > 0) || !finite(dtS)) return bad("dtS", "> 0 and finite");
  if (!(outputLimitV > 0) || !finite(outputLimitV)) return bad("outputLimitV", "> 0 and finite");
  if (!(integratorLimitV >= 0) || !finite(integratorLimitV)) return bad("integratorLimitV", ">= 0 and finite");
  if (!(kp >= 0) || !finite(kp)) return bad("kp", ">= 0 and finite");
  if (!(ki >= 0) || !finite(ki)) return bad("ki", ">= 0 and finite");
  if (!(kd >= 0) || !finite(kd)) return bad("kd", ">= 0 and finite");
  if (!(derivativeFilterTauS >= 0) || !finite(derivativeFilterTauS))
    return bad("derivativeFilterTauS", ">= 0 and finite");
  if (!(resetThreshold >= 0) || std::isnan(resetThreshold)) return bad("resetThreshold", ">= 0");
  return Ok{};
}

Pid::Pid(const PidParams& params) : params_(params) {
  if (Status s = params.validate(); !s.ok()) throw std::invalid_argument(s.error().message);
}

Status Pid::setParams(const PidParams& params) {
  if (Status s = params.validate(); !s.ok()) return s;
  params_ = params;
  integralV_ = std::clamp(integralV_, -params_.integratorLimitV, params_.integratorLimitV);
  return Ok{};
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
