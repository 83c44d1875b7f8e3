#pragma once
// ISO 230-2 bidirectional positioning test of one linear axis: targets P_i (i = 1…m), each
// approached n times in the positive (↑) and the negative (↓) direction; x_ij↑ = P_ij↑ − P_i is the
// positional deviation (measured position − target, µm) of approach j. The standard's quantities:
//
//   per target i:
//     x̄_i↑ = (1/n) Σ_j x_ij↑, x̄_i↓ likewise            mean unidirectional positional deviation
//     x̄_i  = (x̄_i↑ + x̄_i↓)/2                          mean bidirectional positional deviation
//     B_i  = x̄_i↑ − x̄_i↓                                reversal value
//     s_i↑ = √( Σ_j (x_ij↑ − x̄_i↑)² / (n − 1) )          estimator of the unidirectional repeatability
//     R_i↑ = 4 s_i↑, R_i↓ = 4 s_i↓                       unidirectional repeatability
//     R_i  = max(2 s_i↑ + 2 s_i↓ + |B_i|, R_i↑, R_i↓)   bidirectional repeatability
//   per axis:
//     E↑ = max_i x̄_i↑ − min_i x̄_i↑, E↓ likewise        unidirectional systematic positional deviation
//     E  = max_i(x̄_i↑, x̄_i↓) − min_i(x̄_i↑, x̄_i↓)       bidirectional systematic positional deviation
//     M  = max_i x̄_i − min_i x̄_i                        mean bidirectional positional deviation
//     R↑ = max_i R_i↑, R↓ = max_i R_i↓, R = max_i R_i   repeatability
//     B  = max_i |B_i|, B̄ = (1/m) Σ_i B_i               reversal value, mean reversal value
//     A↑ = max_i(x̄_i↑ + 2 s_i↑) − min_i(x̄_i↑ − 2 s_i↑), A↓ likewise   unidirectional accuracy
//     A  = max_i(x̄_i↑ + 2 s_i↑, x̄_i↓ + 2 s_i↓) − min_i(x̄_i↑ − 2 s_i↑, x̄_i↓ − 2 s_i↓)   accuracy
//
// Expanded uncertainty U = k·u, k = 2, by first-order propagation (GUM 5.1) at the extremal
// positions of each max/min (the arguments found above), with independent contributions:
//   u²(x̄_i↑) = s_i↑²/n + u_dev²         type A of the mean, plus the instrument's position-dependent
//                                         error u_dev (uncorrelated between positions)
//   u(s_i↑)  = s_i↑ / √(2(n − 1))         sampling of a standard deviation (normal data)
//   scale: a relative scale error u_rel of the instrument (e.g. the M⁻¹ calibration) shifts a
//          deviation by u_rel·P; a difference between positions P_a and P_b gets u_rel·|P_a − P_b|.
// Hence, with a, b the positions of the maximum and the minimum:
//   u²(E↑) = u²(x̄_a↑) + u²(x̄_b↑) + (u_rel·(P_a − P_b))², E↓, E and M alike (u²(x̄_i) =
//            (s_i↑² + s_i↓²)/(4n) + u_dev²);
//   u²(A)  = u²(E-like term) + 4 u²(s_a) + 4 u²(s_b);
//   u²(B_i) = s_i↑²/n + s_i↓²/n (same position: u_dev and the scale cancel); B at its argument;
//   u(R_i↑) = 4 u(s_i↑); u²(R_i) = 4u²(s_i↑) + 4u²(s_i↓) + u²(B_i) when the first term is the max.
// B̄: u² = Σ_i u²(B_i) / m². Every target must be approached at least twice in each direction.
// Pure functions, any thread.

#include <string>
#include <vector>

#include "mtp/base/Result.h"

namespace mtp {

/// The measured deviations of one axis (µm).
struct Iso2302Measurements {
  std::vector<double> targetsUm;          ///< P_i, distinct
  std::vector<std::vector<double>> up;    ///< up[i]: x_ij↑ of target i (j = approaches)
  std::vector<std::vector<double>> down;  ///< down[i]: x_ij↓
};

/// Instrument contributions to the uncertainty (see the file comment).
struct Iso2302Instrument {
  double scaleRel = 0;  ///< u_rel: relative standard uncertainty of the measuring scale (1)
  double deviceUm = 0;  ///< u_dev: position-dependent standard uncertainty of one position (µm)
};

/// Per target.
struct Iso2302Target {
  double targetUm = 0;
  int nUp = 0, nDown = 0;
  double meanUp = 0, meanDown = 0, mean = 0;        ///< x̄_i↑, x̄_i↓, x̄_i
  double sUp = 0, sDown = 0;                        ///< s_i↑, s_i↓
  double reversal = 0;                              ///< B_i
  double repeatUp = 0, repeatDown = 0, repeat = 0;  ///< R_i↑, R_i↓, R_i
};

/// An axis quantity with its expanded uncertainty (k = 2) and where it was found.
struct Iso2302Quantity {
  double value = 0;
  double expandedUm = 0;  ///< U = 2u
  double atUm = 0;        ///< target of the maximum (repeatability, reversal); of the max for ranges
  double toUm = 0;        ///< target of the minimum (ranges); = atUm otherwise
};

/// The test's results (µm).
struct Iso2302Result {
  std::vector<Iso2302Target> targets;  ///< ascending P_i
  int repeats = 0;                     ///< smallest n over targets and directions
  Iso2302Quantity eUp, eDown, e, m, rUp, rDown, r, b, bMean, aUp, aDown, a;
  static constexpr double kCoverage = 2.0;
};

/// Evaluates the test. Errors AnalysisErrc::Iso230Input naming what is wrong: sizes of up/down differ from
/// the targets, fewer than 2 targets, a target with fewer than 2 approaches in a direction,
/// repeated or non-finite targets or deviations, negative instrument uncertainties.
Result<Iso2302Result> evaluateIso2302(const Iso2302Measurements& data, const Iso2302Instrument& instrument = {});

}  // namespace mtp
