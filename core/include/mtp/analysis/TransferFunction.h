#pragma once
// Continuous SISO transfer functions with a pure delay, L(s) = K·N(s)/D(s)·e^{−sT}, evaluated exactly
// (complex arithmetic, no Padé approximation), and the loop pieces of chapter 5/6 as transfer
// functions: plant β·c/(s² + αs), PID, lead-lag (eq. 6.15). Coefficients highest power first.

#include <complex>
#include <vector>

#include "mtp/base/Result.h"
#include "mtp/control/LeadLag.h"
#include "mtp/control/MotorModel.h"
#include "mtp/control/Pid.h"

namespace mtp {

/// L(s) = gain·N(s)/D(s)·e^{−s·delayS}.
struct TransferFunction {
  std::vector<double> num{1.0};
  std::vector<double> den{1.0};
  double gain = 1.0;
  double delayS = 0.0;
  bool operator==(const TransferFunction&) const = default;
};

/// Checks the coefficients (finite, non-empty, leading coefficients non-zero after trimming leading
/// zeros, delay ≥ 0, gain finite) and returns the trimmed function; error code AnalysisErrc::BadTransferFunction.
Result<TransferFunction> validated(const TransferFunction& tf);
/// L(jω).
std::complex<double> evaluate(const TransferFunction& tf, double omegaRadS);
/// |L(jω)| in dB.
double magnitudeDb(const TransferFunction& tf, double omegaRadS);
/// Continuous (unwrapped) phase of L(jω) in rad for ω > 0: the sum of the arguments of the root
/// factors (jω − z) minus those of (jω − p), plus arg(gain·n_lead/d_lead) ∈ {0, π}, minus ωT.
double continuousPhaseRad(const TransferFunction& tf, double omegaRadS);
/// Series connection a·b (delays add).
TransferFunction series(const TransferFunction& a, const TransferFunction& b);

/// Plant X(s)/V(s) = outputPerRad·β/(s² + αs) (eq. 5.11).
TransferFunction plantTransferFunction(const MotorParams& m, double outputPerRad = kLcamUmPerRad);
/// PID kp + ki/s + kd·s/(τ_f·s + 1), saturation and anti-windup ignored.
TransferFunction pidTransferFunction(const PidParams& p);
/// Lead-lag K·(T_d·s + 1)/(T_l·s + 1) of eq. 6.15.
TransferFunction leadLagTransferFunction(const LeadLagParams& p);

}  // namespace mtp
