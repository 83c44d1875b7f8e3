#pragma once
// Lead-lag compensator of eq. 6.15, LL(s) = K·(T_lead·s + 1)/(T_lag·s + 1), discretized with the
// bilinear (Tustin) transform at dtS. Default: T_lead = 9.98e-4 s, T_lag = 3.005e-1 s, K = 1
// (−3 dB near 3.3 rad/s, Fig 6.28). Fixed dtS; no allocation.

#include <complex>

#include "mtp/base/Result.h"

namespace mtp {

/// Lead-lag parameters (s).
struct LeadLagParams {
  double gain = 1.0;
  double leadTimeS = 9.98e-4;
  double lagTimeS = 3.005e-1;
  double dtS = 0.001;
  bool operator==(const LeadLagParams&) const = default;
  /// Ok, or ControlErrc::BadLeadLag naming the field (dtS > 0, time constants ≥ 0, all finite).
  Status validate() const;
};

/// A steppable lead-lag filter.
class LeadLag {
 public:
  /// Throws std::invalid_argument for parameters validate() refuses (configuration time only).
  explicit LeadLag(const LeadLagParams& params = {});
  /// New coefficients at a tick boundary, keeping the filter's memory (last input and output).
  /// Refuses (unchanged) what validate() refuses. Never throws, never allocates.
  Status setParams(const LeadLagParams& params);

  /// One tick; returns the filtered output.
  double step(double input);
  /// Sets the filter to steady state with output (and input) `value`.
  void reset(double value = 0.0);

  /// Continuous LL(jω) of eq. 6.15.
  std::complex<double> continuousResponse(double omegaRadS) const;
  /// Discrete (Tustin) response H(e^{jωΔt}).
  std::complex<double> discreteResponse(double omegaRadS) const;
  const LeadLagParams& params() const { return params_; }

 private:
  LeadLagParams params_;
  double b0_ = 0.0, b1_ = 0.0, a1_ = 0.0;  // y_n = b0·x_n + b1·x_{n−1} − a1·y_{n−1}
  double lastIn_ = 0.0, lastOut_ = 0.0;
};

}  // namespace mtp
