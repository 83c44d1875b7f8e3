#pragma once
// One vision measurement as delivered to the control loop.

#include <cstdint>

#include "mtp/geometry/Pose2.h"
#include "mtp/target/TargetLayout.h"

namespace mtp {

/// A processed camera frame: x̄ (target relative to the principal point, LCD axes, µm / rad).
struct FrameSample {
  std::int64_t exposureMidNs = 0;  ///< mid-exposure time (what the measurement refers to)
  std::int64_t readyNs = 0;        ///< when it reached the control loop
  Pose2 measured;                  ///< x̄ (after subtracting the decoded offset for digital code)
  bool valid = false;              ///< estimator succeeded (and, for digital code, parity ok)
  double quality = 0;
  TargetPlacement target;  ///< target that was on the LCD at exposure
  int codeX = -1;          ///< decoded offset code words (digital code; −1 = none)
  int codeY = -1;
  bool parityError = false;
  /// The estimator's own σ of measured.x, .y (LCD µm) and .theta (rad); 0 = none reported.
  double sigmaXUm = 0, sigmaYUm = 0, sigmaThetaRad = 0;
  /// CameraFrame::exposureHalfWindowNs; VisionRole refuses a frame whose window holds a target
  /// change (`straddlesTargetChange`): it may show either target, or both.
  std::int64_t exposureHalfWindowNs = 0;
  bool straddlesTargetChange = false;
  bool operator==(const FrameSample&) const = default;
};

}  // namespace mtp
