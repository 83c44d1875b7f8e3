// Tustin discretization of the lead-lag compensator of eq. 6.15.
#include "mtp/control/LeadLag.h"
#include "mtp/control/ControlErrc.h"

#include <cmath>
#include <stdexcept>

namespace mtp {

Status LeadLagParams::validate() const {
  if (!(dtS > 0) || !std::isfinite(dtS))
    return Status::fail(ControlErrc::BadLeadLag, "lead-lag dtS must be > 0 and finite");
  if (!(leadTimeS >= 0) || !(lagTimeS >= 0) || !std::isfinite(leadTimeS) || !std::isfinite(lagTimeS))
    return Status::fail(ControlErrc::BadLeadLag, "lead-lag time constants must be >= 0 and finite");
  if (!std::isfinite(gain)) return Status::fail(ControlErrc::BadLeadLag, "lead-lag gain must be finite");
  return Ok{};
}

LeadLag::LeadLag(const LeadLagParams& params) : params_() {
  if (Status s = params.validate(); !s.ok()) throw std::invalid_argument(s.error().message);
  (void)setParams(params);
}

Status LeadLag::setParams(const LeadLagParams& params) {
  if (Status s = params.validate(); !s.ok()) return s;
  params_ = params;
  // s = (2/h)(1 − z⁻¹)/(1 + z⁻¹):  K[(2T_d/h + 1) + (1 − 2T_d/h)z⁻¹] / [(2T_l/h + 1) + (1 − 2T_l/h)z⁻¹]
  const double kd = 2.0 * params.leadTimeS / params.dtS, kl = 2.0 * params.lagTimeS / params.dtS;
  const double d0 = kl + 1.0;
  b0_ = params.gain * (kd + 1.0) / d0;
  b1_ = params.gain * (1.0 - kd) / d0;
  a1_ = (1.0 - kl) / d0;
  return Ok{};
}

void LeadLag::reset(double value) {
  lastOut_ = value;
  lastIn_ = params_.gain != 0 ? value / params_.gain : 0.0;
}

double LeadLag::step(double input) {
  if (!std::isfinite(input)) input = lastIn_;
  const double y = b0_ * input + b1_ * lastIn_ - a1_ * lastOut_;
  lastIn_ = input;
  lastOut_ = y;
  return y;
}

std::complex<double> LeadLag::continuousResponse(double omegaRadS) const {
  const std::complex<double> s(0.0, omegaRadS);
  return params_.gain * (params_.leadTimeS * s + 1.0) / (params_.lagTimeS * s + 1.0);
}

std::complex<double> LeadLag::discreteResponse(double omegaRadS) const {
  const std::complex<double> zi = std::exp(std::complex<double>(0.0, -omegaRadS * params_.dtS));
  return (b0_ + b1_ * zi) / (1.0 + a1_ * zi);
}

}  // namespace mtp
