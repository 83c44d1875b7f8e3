#include "mtp/vision/PerpendicularLineFit.h"

#include <cmath>

namespace mtp {

double perpendicularFitF(const LineSums& d1, const LineSums& d2, double a1) {
  // eq. 4.26
  return d1.sx * d1.sy / d1.n - d1.sxy + a1 * (d1.sxx - d1.sx * d1.sx / d1.n) +
         (d2.sx * d2.sy / d2.n - d2.sxy) / (a1 * a1) + (d2.sx * d2.sx / d2.n - d2.sxx) / (a1 * a1 * a1);
}

double perpendicularFitDf(const LineSums& d1, const LineSums& d2, double a1) {
  // eq. 4.27
  const double a3 = a1 * a1 * a1;
  return d1.sxx - d1.sx * d1.sx / d1.n + 2.0 / a3 * (d2.sxy - d2.sx * d2.sy / d2.n) +
         3.0 / (a3 * a1) * (d2.sxx - d2.sx * d2.sx / d2.n);
}

namespace {
// Ordinary regression y = m·x + b; false when the x spread vanishes.
bool regression(const LineSums& s, double& m, double& b) {
  const double den = s.n * s.sxx - s.sx * s.sx;
  if (!(s.n > 0) || !(std::abs(den) > 1e-300)) return false;
  m = (s.n * s.sxy - s.sx * s.sy) / den;
  b = (s.sy - m * s.sx) / s.n;
  return std::isfinite(m) && std::isfinite(b);
}
}  // namespace

PerpendicularLineFit fitPerpendicularLines(const LineSums& ds1, const LineSums& ds2, int maxIterations,
                                           double epsilon) {
  PerpendicularLineFit r;
  const bool ok1 = regression(ds1, r.m1, r.b1);
  const bool ok2 = regression(ds2, r.m2, r.b2);
  r.valid = ok1 && ok2 && r.m1 != r.m2;
  if (!(ds1.n > 0) || !(ds2.n > 0)) return r;
  double a = r.m1;  // pseudocode step 2: a1(0) = m1
  for (int j = 1; j <= maxIterations && ok1 && a != 0.0; ++j) {
    r.iterations = j;
    const double df = perpendicularFitDf(ds1, ds2, a);
    if (df == 0.0 || !std::isfinite(df)) break;
    const double next = a - perpendicularFitF(ds1, ds2, a) / df;  // eq. 4.28
    if (!std::isfinite(next) || next == 0.0) break;
    if (std::abs(next - a) <= epsilon * std::abs(a)) {  // eq. 4.29
      a = next;
      r.converged = true;
      break;
    }
    a = next;
  }
  if (r.converged) {
    r.a1 = a;
    r.a0 = (ds1.sy - a * ds1.sx) / ds1.n;  // eq. 4.24
    r.a2 = (ds2.sy + ds2.sx / a) / ds2.n;  // eq. 4.25
    r.valid = true;
  }
  return r;
}

Eigen::Vector2d PerpendicularLineFit::intersection() const {
  if (converged) {
    const double x = (a2 - a0) / (a1 + 1.0 / a1);
    return {x, a0 + a1 * x};
  }
  const double x = (b2 - b1) / (m1 - m2);
  return {x, b1 + m1 * x};
}

double PerpendicularLineFit::relativeTheta() const {
  return converged ? std::atan(1.0 / a1) : std::atan(1.0 / m1);  // eq. 4.30
}

}  // namespace mtp
