#pragma once
// Perpendicular-constrained least squares of two point sets (eq. 4.11-4.29):
//   DS1: y = a0 + a1·x,  DS2: y = a2 − x/a1,  minimizing vertical residuals (eq. 4.12),
// a1 found by Newton-Raphson on f(a1) = 0 (eq. 4.26-4.28) until |Δa1| ≤ ε|a1| (eq. 4.29).

#include <Eigen/Core>

namespace mtp {

/// Sums of eq. 4.23 of one data set (weights 1 unless given).
struct LineSums {
  double n = 0;    ///< n1 / n2
  double sx = 0;   ///< v1 / w1 = Σx
  double sy = 0;   ///< v2 / w2 = Σy
  double sxy = 0;  ///< v3 / w3 = Σxy
  double sxx = 0;  ///< v4 / w4 = Σx²
  void add(double x, double y, double w = 1.0) {
    n += w;
    sx += w * x;
    sy += w * y;
    sxy += w * x * y;
    sxx += w * x * x;
  }
  bool operator==(const LineSums&) const = default;
};

/// Outcome of the pseudocode: the constrained model, or the fallback generic lines.
struct PerpendicularLineFit {
  double a0 = 0, a1 = 0, a2 = 0;  ///< eq. 4.11 (valid when converged)
  double m1 = 0, b1 = 0;          ///< pseudocode step 1: ŷ1 = m1·x + b1 (regression of DS1)
  double m2 = 0, b2 = 0;          ///< ŷ2 = m2·x + b2 (regression of DS2)
  int iterations = 0;
  bool converged = false;  ///< Status = "Success"
  bool valid = false;      ///< false: degenerate data (not even the fallback exists)
  /// Target location: intersection of eq. 4.11's lines, or of ŷ1, ŷ2 when not converged.
  Eigen::Vector2d intersection() const;
  /// Relative orientation θ̃ = atan(1/a1) (eq. 4.30), or of the fallback line DS2 ⟂.
  double relativeTheta() const;
  bool operator==(const PerpendicularLineFit&) const = default;
};

/// f(a1) of eq. 4.26 and f'(a1) of eq. 4.27.
double perpendicularFitF(const LineSums& ds1, const LineSums& ds2, double a1);
double perpendicularFitDf(const LineSums& ds1, const LineSums& ds2, double a1);

/// The pseudocode of § Step 2: regression start a1(0) = m1, Newton-Raphson (eq. 4.28), fallback.
PerpendicularLineFit fitPerpendicularLines(const LineSums& ds1, const LineSums& ds2, int maxIterations, double epsilon);

}  // namespace mtp
