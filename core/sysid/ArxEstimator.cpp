// ARX(2,1) least squares with instrumental-variable refinement (eq. 5.8).
#include "mtp/sysid/ArxEstimator.h"
#include "mtp/sysid/SysidErrc.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

namespace mtp {
namespace {

bool allFinite(std::span<const double> v) {
  return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
}

}  // namespace

std::vector<double> simulateArx(const ArxParams& arx, std::span<const double> u, double y1, double y2) {
  std::vector<double> y(u.size());
  for (std::size_t n = 0; n < u.size(); ++n) {
    const double yn = -arx.a1 * y1 - arx.a2 * y2 + arx.b0 * u[n];
    y[n] = yn;
    y2 = y1;
    y1 = yn;
  }
  return y;
}

Result<ArxParams> estimateArx21(std::span<const double> u, std::span<const double> y, double dtS,
                                const ArxEstimatorOptions& options) {
  if (u.size() != y.size())
    return Result<ArxParams>::fail(SysidErrc::BadInput, "input and output records differ in length");
  if (u.size() < 10) return Result<ArxParams>::fail(SysidErrc::BadInput, "need at least 10 samples");
  if (!(dtS > 0)) return Result<ArxParams>::fail(SysidErrc::BadInput, "sample period must be > 0");
  if (!allFinite(u) || !allFinite(y))
    return Result<ArxParams>::fail(SysidErrc::BadInput, "records contain non-finite values");

  const Eigen::Index m = static_cast<Eigen::Index>(u.size()) - 2;
  Eigen::MatrixX3d phi(m, 3);
  Eigen::VectorXd target(m);
  for (Eigen::Index i = 0; i < m; ++i) {
    const auto n = static_cast<std::size_t>(i + 2);
    phi.row(i) << -y[n - 1], -y[n - 2], u[n];
    target(i) = y[n];
  }
  // Column scaling keeps the normal equations well conditioned (θ in rad, u in V differ by 10³…10⁴).
  const Eigen::Array3d scale = phi.colwise().norm().array().max(1e-300);
  const Eigen::MatrixX3d phiS = phi.array().rowwise() / scale.transpose();
  auto qr = phiS.colPivHouseholderQr();
  if (qr.rank() < 3)
    return Result<ArxParams>::fail(SysidErrc::Singular, "regressors are not persistently exciting (rank < 3)");
  Eigen::Vector3d theta = (qr.solve(target).array() / scale).matrix();

  // Instrumental variables: z_n = [−ŷ_{n−1}, −ŷ_{n−2}, u_n] with ŷ the noise-free output of the
  // current estimate; uncorrelated with the quantization error, hence unbiased.
  for (int it = 0; it < options.instrumentalIterations; ++it) {
    const ArxParams cur{theta(0), theta(1), theta(2), dtS};
    const std::vector<double> yh = simulateArx(cur, u.subspan(2), y[1], y[0]);
    if (!allFinite(yh)) break;
    Eigen::MatrixX3d z(m, 3);
    for (Eigen::Index i = 0; i < m; ++i) {
      const auto n = static_cast<std::size_t>(i);
      const double ym1 = n >= 1 ? yh[n - 1] : y[1];
      const double ym2 = n >= 2 ? yh[n - 2] : (n == 1 ? y[1] : y[0]);
      z.row(i) << -ym1, -ym2, u[n + 2];
    }
    const Eigen::MatrixX3d zS = z.array().rowwise() / scale.transpose();
    const Eigen::Matrix3d lhs = zS.transpose() * phiS;
    const Eigen::Vector3d rhs = zS.transpose() * target;
    auto lu = lhs.fullPivLu();
    if (lu.rank() < 3) break;
    const Eigen::Vector3d next = (lu.solve(rhs).array() / scale).matrix();
    if (!next.allFinite()) break;
    theta = next;
  }
  return ArxParams{theta(0), theta(1), theta(2), dtS};
}

double fitPercent(std::span<const double> measured, std::span<const double> simulated) {
  const std::size_t n = std::min(measured.size(), simulated.size());
  if (n == 0) return 0.0;
  double mean = 0.0;
  for (std::size_t i = 0; i < n; ++i) mean += measured[i];
  mean /= static_cast<double>(n);
  double num = 0.0, den = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    num += (measured[i] - simulated[i]) * (measured[i] - simulated[i]);
    den += (measured[i] - mean) * (measured[i] - mean);
  }
  if (!std::isfinite(num)) return -1e9;
  if (den <= 0) return num <= 0 ? 100.0 : -1e9;
  return 100.0 * (1.0 - std::sqrt(num / den));
}

StepErrorReport stepErrorBound(std::span<const double> plant, std::span<const double> model, double dtS) {
  StepErrorReport r;
  const std::size_t n = std::min(plant.size(), model.size());
  if (n == 0) return r;
  for (std::size_t i = 0; i < n; ++i) r.maxAbsError = std::max(r.maxAbsError, std::abs(plant[i] - model[i]));
  r.finalAbsError = std::abs(plant[n - 1] - model[n - 1]);
  const std::size_t start = n - std::max<std::size_t>(1, n / 5);
  const double e0 = std::abs(plant[start] - model[start]);
  const double span = static_cast<double>(n - 1 - start) * dtS;
  r.finalGrowthPerS = span > 0 ? (r.finalAbsError - e0) / span : 0.0;
  return r;
}

}  // namespace mtp
