#pragma once
// The identification experiment of chapter 5 on a simulated axis: the chirp drives the plant open
// loop, the quantized encoder angle is recorded at 1 kHz (as in the dissertation, so the table's
// travel does not matter), ARX(2,1) is estimated, and the model is validated on a held-out record (a
// seeded random multisine of the same amplitude band, 10 s) by free-run simulation.

#include <cstdint>
#include <vector>

#include "mtp/base/Result.h"
#include "mtp/control/AxisPlant.h"
#include "mtp/sysid/ArxEstimator.h"
#include "mtp/sysid/Chirp.h"

namespace mtp {

/// Options of the experiment.
struct SysidExperimentOptions {
  ChirpParams chirp;
  double validationS = 10.0;  ///< length of the held-out record
  std::uint64_t seed = 1;     ///< initial sub-count shaft angle and the validation multisine
  ArxEstimatorOptions estimator;
  bool operator==(const SysidExperimentOptions&) const = default;
};

/// What came out.
struct SysidReport {
  ArxParams estimated;
  ArxParams plantArx;                 ///< the plant's own ARX (exact for an ARX plant; eq. 5.9 for a continuous one)
  double fitPercent = 0.0;            ///< held-out validation fit (free run)
  double estimationFitPercent = 0.0;  ///< free-run fit on the chirp record itself
  int samples = 0;                    ///< chirp samples used
  double maxAbsAngleRad = 0.0;        ///< largest |θ| reached during the chirp
  StepErrorReport stepError;          ///< Fig 5.12: 5 V step for 5 s, plant (encoder) vs identified model
  std::vector<double> input;          ///< chirp u_n, V
  std::vector<double> output;         ///< encoder angle θ_n, rad
};

/// Runs the experiment; fails when the estimator does.
Result<SysidReport> runSysidExperiment(const AxisPlantParams& plant, const SysidExperimentOptions& options = {});

}  // namespace mtp
