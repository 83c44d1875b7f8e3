// Eq. 5.14-5.15: eigenvalues of the model loop closed through its own output.
#include "mtp/control/AugmentedStability.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>

namespace mtp {

Eigen::Matrix2d augmentedMatrix(const StateSpace2& model, double outputPerRad, double gain) {
  Eigen::RowVector2d c(outputPerRad, 0.0);
  return model.a - gain * model.b * c;
}

AugmentedStability checkAugmentedStability(const StateSpace2& model, double outputPerRad, double gain) {
  const Eigen::Matrix2d m = augmentedMatrix(model, outputPerRad, gain);
  const double tr = m.trace(), det = m.determinant();
  const std::complex<double> root = std::sqrt(std::complex<double>(tr * tr / 4.0 - det, 0.0));
  AugmentedStability r;
  r.eigenvalues = {tr / 2.0 + root, tr / 2.0 - root};
  r.spectralRadius = std::max(std::abs(r.eigenvalues[0]), std::abs(r.eigenvalues[1]));
  r.stable = r.spectralRadius < 1.0;
  return r;
}

}  // namespace mtp
