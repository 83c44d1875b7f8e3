#include "mtp/vision/GaussianLogFit.h"
#include "mtp/vision/VisionErrc.h"

#include <Eigen/Dense>
#include <cmath>

namespace mtp {

Result<GaussianFit> fitGaussianLog(std::span<const double> x, std::span<const double> y) {
  const std::size_t n = std::min(x.size(), y.size());
  double xm = 0;
  int m = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (y[i] > 0 && std::isfinite(y[i]) && std::isfinite(x[i])) {
      xm += x[i];
      ++m;
    }
  if (m < 3)
    return Result<GaussianFit>::fail(VisionErrc::BadProfile, "fewer than 3 positive samples for the Gaussian fit");
  xm /= m;
  // Normal equations of eq. C.7 (Vandermonde of eq. C.5 in centred x).
  Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
  Eigen::Vector3d aty = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    if (!(y[i] > 0) || !std::isfinite(y[i]) || !std::isfinite(x[i])) continue;
    const double xc = x[i] - xm;
    const Eigen::Vector3d row(1.0, xc, xc * xc);
    ata += row * row.transpose();
    aty += row * std::log(y[i]);
  }
  const Eigen::Vector3d abc = ata.ldlt().solve(aty);
  const double a = abc[0], b = abc[1], c = abc[2];
  if (!(c < -1e-9) || !std::isfinite(a) || !std::isfinite(b))
    return Result<GaussianFit>::fail(VisionErrc::BadProfile, "log-parabola is not concave: no Gaussian peak");
  GaussianFit g;  // eq. C.4
  g.sigma = std::sqrt(-1.0 / (2.0 * c));
  g.mean = -b / (2.0 * c) + xm;
  g.amplitude = std::exp(a - b * b / (4.0 * c));
  return g;
}

}  // namespace mtp
