#pragma once
// ARX(2,1) identification of eq. 5.8 by linear least squares (Eigen), optionally refined by an
// instrumental-variable step (instruments = the first estimate's simulated output) that removes the
// bias encoder quantization puts on ordinary least squares; free-run simulation, fit % and the
// step-response error of Fig 5.12. Units follow the data (rad and V for the encoder record).

#include <span>
#include <vector>

#include "mtp/base/Result.h"
#include "mtp/control/MotorModel.h"

namespace mtp {

/// How to estimate.
struct ArxEstimatorOptions {
  int instrumentalIterations = 2;  ///< 0 = plain least squares
  bool operator==(const ArxEstimatorOptions&) const = default;
};

/// y_n + a1·y_{n−1} + a2·y_{n−2} = b0·u_n from records u, y of equal length (≥ 10 samples, finite,
/// persistently exciting). Error codes: SysidErrc::BadInput, SysidErrc::Singular.
Result<ArxParams> estimateArx21(std::span<const double> u, std::span<const double> y, double dtS,
                                const ArxEstimatorOptions& options = {});

/// Free-run output of the ARX model driven by u, starting from y_{−1} = y1, y_{−2} = y2.
std::vector<double> simulateArx(const ArxParams& arx, std::span<const double> u, double y1 = 0.0, double y2 = 0.0);

/// 100·(1 − ‖y − ŷ‖/‖y − mean(y)‖) (NRMSE fit); −inf-safe: returns a large negative number for a bad model.
double fitPercent(std::span<const double> measured, std::span<const double> simulated);

/// Fig 5.12: error between plant and model step responses.
struct StepErrorReport {
  double maxAbsError = 0.0;      ///< max |e| over the record
  double finalAbsError = 0.0;    ///< |e| at the end
  double finalGrowthPerS = 0.0;  ///< mean d|e|/dt over the last 20 % of the record
  bool operator==(const StepErrorReport&) const = default;
};
/// Compares equal-length plant and model responses sampled at dtS.
StepErrorReport stepErrorBound(std::span<const double> plant, std::span<const double> model, double dtS);

}  // namespace mtp
