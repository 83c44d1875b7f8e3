#pragma once
// Polynomial roots (companion-matrix eigenvalues) and the continuous loop phase built from them.

#include <complex>
#include <vector>

#include "mtp/analysis/TransferFunction.h"

namespace mtp {

/// Roots of c[0]·s^n + … + c[n] (c[0] ≠ 0), via the eigenvalues of the companion matrix.
std::vector<std::complex<double>> polynomialRoots(const std::vector<double>& coefficientsHighFirst);

/// Continuous phase of a (validated) transfer function with its roots computed once.
class LoopPhase {
 public:
  explicit LoopPhase(const TransferFunction& tf);
  /// Unwrapped ∠L(jω), rad, continuous in ω > 0 (see continuousPhaseRad()).
  double phase(double omegaRadS) const;

 private:
  TransferFunction tf_;
  std::vector<std::complex<double>> zeros_, poles_;
  double offset_ = 0.0;
};

}  // namespace mtp
