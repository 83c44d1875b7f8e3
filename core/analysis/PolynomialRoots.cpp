// Companion-matrix polynomial roots.
#include "mtp/analysis/PolynomialRoots.h"

#include <Eigen/Eigenvalues>

namespace mtp {

std::vector<std::complex<double>> polynomialRoots(const std::vector<double>& c) {
  std::vector<std::complex<double>> roots;
  if (c.size() < 2 || c.front() == 0.0) return roots;
  // Exact zero roots first (trailing zero coefficients), so integrators are exactly at s = 0.
  std::size_t n = c.size() - 1;
  while (n > 0 && c[n] == 0.0) {
    roots.emplace_back(0.0, 0.0);
    --n;
  }
  if (n == 0) return roots;
  const auto deg = static_cast<Eigen::Index>(n);
  Eigen::MatrixXd comp = Eigen::MatrixXd::Zero(deg, deg);
  for (Eigen::Index j = 0; j < deg; ++j) comp(0, j) = -c[static_cast<std::size_t>(j + 1)] / c[0];
  for (Eigen::Index i = 1; i < deg; ++i) comp(i, i - 1) = 1.0;
  Eigen::EigenSolver<Eigen::MatrixXd> es(comp, false);
  for (Eigen::Index i = 0; i < deg; ++i) roots.push_back(es.eigenvalues()(i));
  return roots;
}

}  // namespace mtp
