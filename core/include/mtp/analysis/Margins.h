#pragma once
// Gain and phase margins of a loop L(s) = K·N(s)/D(s)·e^{−sT}, with the delay evaluated exactly.
//  - gain crossover: the lowest ω > 0 with |L(jω)| = 1; phase margin = 180° + ∠L there, wrapped to (−180°, 180°];
//  - phase crossover: the lowest ω > 0 where the continuous phase reaches −180° (mod 360°);
//    gain margin = −20·log10|L(jω_pc)| dB.
// Found by an adaptive logarithmic scan (steps limited so the delay phase moves < 0.05 rad) from
// 1e-6 to 1e7 rad/s, then bisection to machine precision.

#include <optional>

#include "mtp/analysis/TransferFunction.h"
#include "mtp/base/Result.h"

namespace mtp {

/// Margins; an empty optional where there is no crossover in the scanned band.
struct Margins {
  std::optional<double> gainCrossoverRadS;
  std::optional<double> phaseMarginDeg;
  std::optional<double> phaseCrossoverRadS;
  std::optional<double> gainMarginDb;
  bool operator==(const Margins&) const = default;
};

/// Computes the margins; fails with AnalysisErrc::BadTransferFunction for invalid coefficients or a delay
/// outside [0, 1000] s.
Result<Margins> computeMargins(const TransferFunction& tf);

}  // namespace mtp
