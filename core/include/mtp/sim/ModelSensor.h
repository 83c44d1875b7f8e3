#pragma once
// The measurement an ideal camera + estimator would make on the simulated bench: x̄ of eq. 6.1
// (target displacement on the LCD from the start target, minus the drawn code offset (eq. 6.3),
// minus the true stage displacement), read from the simulated LCD and stage at the exposure time.
// It is a simulated sensor (the "ideal" and "model" vision of RunConfig), part of the bench: the
// loop's data path only ever sees its output. Thread: any (the stage and LCD guard their history).

#include <optional>

#include "mtp/geometry/Pose2.h"
#include "mtp/sim/SimulatedLcd.h"
#include "mtp/sim/SimulatedStage.h"
#include "mtp/target/LcdGeometry.h"
#include "mtp/target/TargetState.h"

namespace mtp {

/// One exact measurement.
struct ModelMeasurement {
  Pose2 xBar;         ///< x̄ − x_offset (LCD axes, µm; θ in rad)
  TargetState shown;  ///< the target on the LCD at the exposure
  bool operator==(const ModelMeasurement&) const = default;
};

/// Exact x̄ of the simulated bench.
class ModelSensor {
 public:
  ModelSensor(const LcdGeometry& lcd, TargetPattern pattern, const TargetPlacement& start, const SimulatedStage& stage,
              const SimulatedLcd& display);
  /// x̄ at tNs; nullopt before any target was shown.
  std::optional<ModelMeasurement> measure(std::int64_t tNs) const;

 private:
  LcdGeometry lcd_;
  TargetPattern pattern_;
  Eigen::Vector2d ref0_;
  const SimulatedStage& stage_;
  const SimulatedLcd& display_;
};

}  // namespace mtp
