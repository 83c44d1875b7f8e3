#pragma once
// The three controlled axes of a run, X, Y and θ (Fig 6.1), built from its configuration. The
// controller's knowledge of the plant (Ĝ and the feed-forward) is the configured, possibly
// calibrated, model; the bench's plant keeps its own physics.

#include <array>

#include "mtp/base/Result.h"
#include "mtp/runtime/AxisLoop.h"
#include "mtp/runtime/RunConfig.h"

namespace mtp {

class RunAxes {
 public:
  /// X, Y, θ at the run's control period, each with its Smith predictor (eq. 5.12) over its own
  /// model. Error RuntimeErrc::BadConfig naming the gain (AxisLoop::validate).
  static Result<std::array<AxisLoop, 3>> create(const RunConfig& config);
  /// Axis unit per encoder count: µm for X and Y, rad for θ.
  static std::array<double, 3> unitsPerCount();
  /// Axis unit per motor radian (the model's output scale): µm for X and Y, rad for θ.
  static std::array<double, 3> outputPerRad();
};

}  // namespace mtp
