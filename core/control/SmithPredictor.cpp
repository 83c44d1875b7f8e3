// Multi-rate Smith predictor (Fig 5.9, eq. 5.12, Fig 6.13) with a fixed ring buffer of model outputs.
#include "mtp/control/SmithPredictor.h"
#include "mtp/control/ControlErrc.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace mtp {

SmithPredictor::SmithPredictor(const SmithPredictorParams& params) : params_(params) {
  if (!(params.dtS > 0) || !std::isfinite(params.dtS)) throw std::invalid_argument("SmithPredictor: dtS must be > 0");
  if (params.outputPerRad == 0 || !std::isfinite(params.outputPerRad))
    throw std::invalid_argument("SmithPredictor: outputPerRad must be finite and non-zero");
  if (params.historyTicks < 2) throw std::invalid_argument("SmithPredictor: historyTicks must be >= 2");
  ss_ = discretize(params.model, params.dtS);
  history_.resize(static_cast<std::size_t>(params.historyTicks));
}

void SmithPredictor::reset() {
  x_.setZero();
  head_ = count_ = 0;
  correction_ = 0.0;
  hasMeasurement_ = hasEncoder_ = false;
  lastEncoder_ = 0;
}

void SmithPredictor::step(double volts, std::int64_t timeNs, std::int64_t encoderCounts) {
  if (!std::isfinite(volts)) volts = 0.0;
  bool hold = false;
  switch (params_.variant) {
    case PredictorVariant::Linear:
      break;
    case PredictorVariant::FrictionThreshold:  // below the breakaway voltage the table does not move
      hold = std::abs(volts) < params_.frictionThresholdV;
      break;
    case PredictorVariant::EncoderAided:  // eq. 6.14: ΔEN = 0 → x̂_i = x̂_{i−1}
      hold = !hasEncoder_ || encoderCounts == lastEncoder_;
      lastEncoder_ = encoderCounts;
      hasEncoder_ = true;
      break;
  }
  if (!hold) x_ = ss_.a * x_ + ss_.b * volts;
  history_[static_cast<std::size_t>(head_)] = {timeNs, modelOutput()};
  head_ = (head_ + 1) % params_.historyTicks;
  if (count_ < params_.historyTicks) ++count_;
}

Result<double> SmithPredictor::modelAt(std::int64_t timeNs) const {
  if (count_ == 0) return Result<double>::fail(ControlErrc::NoHistory, "the predictor has not been stepped yet");
  const int cap = params_.historyTicks;
  auto at = [&](int logical) -> const Sample& {
    return history_[static_cast<std::size_t>((head_ - count_ + logical + 2 * cap) % cap)];
  };
  const Sample& oldest = at(0);
  const Sample& newest = at(count_ - 1);
  if (timeNs < oldest.timeNs)
    return Result<double>::fail(ControlErrc::ExposureTooOld, "exposure time " + std::to_string(timeNs) +
                                                                 " ns is before the predictor history (oldest " +
                                                                 std::to_string(oldest.timeNs) + " ns)");
  if (timeNs >= newest.timeNs) {
    // An exposure mid-time within the current (not yet finished) tick uses the latest model output.
    const auto slack = static_cast<std::int64_t>(params_.dtS * 1e9);
    if (timeNs - newest.timeNs <= slack) return newest.value;
    return Result<double>::fail(ControlErrc::ExposureInFuture, "exposure time " + std::to_string(timeNs) +
                                                                   " ns is after the latest control tick (" +
                                                                   std::to_string(newest.timeNs) + " ns)");
  }
  int lo = 0, hi = count_ - 1;  // invariant: at(lo).t ≤ t < at(hi).t
  while (hi - lo > 1) {
    const int mid = (lo + hi) / 2;
    if (at(mid).timeNs <= timeNs)
      lo = mid;
    else
      hi = mid;
  }
  const Sample& a = at(lo);
  const Sample& b = at(hi);
  const double span = static_cast<double>(b.timeNs - a.timeNs);
  const double w = span > 0 ? static_cast<double>(timeNs - a.timeNs) / span : 0.0;
  return a.value + w * (b.value - a.value);
}

Status SmithPredictor::applyMeasurement(double measured, std::int64_t exposureTimeNs) {
  if (!std::isfinite(measured)) return Status::fail(ControlErrc::BadMeasurement, "measurement is not finite");
  const Result<double> xHat = modelAt(exposureTimeNs);
  if (!xHat) return xHat.error();
  correction_ = measured - *xHat;  // d̄ = x̄(t_exp) − x̂(t_exp), held until the next measurement
  hasMeasurement_ = true;
  return Ok{};
}

void SmithPredictor::reinitialise(double position, double velocity) {
  x_ << position / params_.outputPerRad, velocity / params_.outputPerRad;
}

AugmentedStability SmithPredictor::stability(double loopGain) const {
  return checkAugmentedStability(ss_, params_.outputPerRad, loopGain);
}

}  // namespace mtp
