#pragma once
// The A_aug eigenvalue check of eq. 5.14-5.15: with the loop closed through the model output,
// u = K·(r − ŝ) and ŝ = x̂ + d̄, the model evolves as x_{n+1} = (A − K·c·B·C)·x_n + …, C = [1 0],
// c = outputPerRad. Bounded-input bounded-state stability requires all eigenvalues inside the unit circle.

#include <array>
#include <complex>

#include "mtp/control/StateSpace2.h"

namespace mtp {

/// Eigenvalues of A_aug and the verdict.
struct AugmentedStability {
  std::array<std::complex<double>, 2> eigenvalues{};
  double spectralRadius = 0.0;
  bool stable = false;  ///< spectralRadius < 1
  bool operator==(const AugmentedStability&) const = default;
};

/// A_aug = A − gain·outputPerRad·B·[1 0] (eq. 5.15 in [θ, ω] coordinates; eigenvalues are coordinate-free).
Eigen::Matrix2d augmentedMatrix(const StateSpace2& model, double outputPerRad, double gain);
/// Eigenvalues of augmentedMatrix() and whether they lie strictly inside the unit circle.
AugmentedStability checkAugmentedStability(const StateSpace2& model, double outputPerRad, double gain);

}  // namespace mtp
