#pragma once
// Everything an estimator needs to know about the optical set-up; built from a Setup by the
// caller (core/vision does not read profiles).

#include "mtp/optics/CameraModel.h"
#include "mtp/target/LcdGeometry.h"
#include "mtp/target/TargetLayout.h"
#include "mtp/vision/EstimatorOptions.h"

namespace mtp {

/// Camera model (nominal M⁻¹ is only a starting value), LCD geometry, target layout, options.
struct EstimatorConfig {
  CameraModel camera;
  LcdGeometry lcd;
  TargetLayout layout;
  EstimatorOptions options;
  bool operator==(const EstimatorConfig&) const = default;
};

}  // namespace mtp
