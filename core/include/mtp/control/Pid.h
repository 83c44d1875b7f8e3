#pragma once
// PID controller in parallel form u = kp·e + ki·∫e dt + kd·ė_f with a first-order derivative filter,
// anti-windup (integrator clamp, conditional integration while saturated, and the dissertation's
// reset threshold: the integral is cleared while |e| exceeds it, § "Experimental Results:
// Non-compensated System"), output saturation with a saturated flag. Fixed dtS; no allocation.
// Units: error in the loop's units (µm for a vision loop), output V.

#include "mtp/base/Result.h"
#include "mtp/control/MotorModel.h"

namespace mtp {

/// Parallel-form gains and limits. Defaults: Fig 6.30 (Kc = 5, Ti = 0.01 min, Td = 0.05 min) at 1 kHz.
struct PidParams {
  double kp = 5.0;                              ///< V per error unit
  double ki = 5.0 / 0.6;                        ///< V per (error unit·s) = Kc/Ti
  double kd = 5.0 * 3.0;                        ///< V per (error unit/s) = Kc·Td
  double derivativeFilterTauS = 0.002;          ///< low-pass on the derivative term; 0 = raw backward difference
  double outputLimitV = kDriveSaturationV;      ///< |u| ≤ this
  double integratorLimitV = kDriveSaturationV;  ///< |ki·∫e| ≤ this
  double resetThreshold = kLcamUmPerRad;        ///< integral cleared while |e| > this (1 rad ≈ 40 µm); 0 = off
  double dtS = 0.001;
  bool operator==(const PidParams&) const = default;

  /// From the dissertation's / LabVIEW's standard form u = Kc·(e + 1/Ti·∫e + Td·ė) with Ti, Td in
  /// minutes (Ti = 0 disables the integral). Other fields keep their defaults.
  static PidParams fromStandardMinutes(double kc, double tiMin, double tdMin, double dtS = 0.001);
  /// Ok, or ControlErrc::BadPid naming the first field that is not finite or out of range (dtS, limits > 0;
  /// gains, filter and reset threshold ≥ 0).
  Status validate() const;
};

/// A steppable PID.
class Pid {
 public:
  /// Throws std::invalid_argument for parameters validate() refuses (configuration time only).
  explicit Pid(const PidParams& params = {});
  /// New gains and limits at a tick boundary, keeping the controller's state: the integral (clamped
  /// to the new integratorLimitV), the derivative memory and the last output. Refuses (state and
  /// gains unchanged) what validate() refuses. Never throws, never allocates.
  Status setParams(const PidParams& params);

  /// One controller tick with control error `error`; returns the saturated output, V.
  double step(double error);
  /// Clears integral, derivative memory and flags.
  void reset();

  bool saturated() const { return saturated_; }    ///< last output was clamped
  double output() const { return output_; }        ///< last (saturated) output, V
  double integralV() const { return integralV_; }  ///< current ki·∫e term, V
  const PidParams& params() const { return params_; }

 private:
  PidParams params_;
  double integralV_ = 0.0;
  double derivativeV_ = 0.0;
  double lastError_ = 0.0;
  bool hasLast_ = false;
  double output_ = 0.0;
  bool saturated_ = false;
};

}  // namespace mtp
