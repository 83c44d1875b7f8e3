#pragma once
// The simulated XYθ_Z stage: three decoupled servo axes (eq. 5.2: X, Y leadscrew axes in µm, θ_Z
// rotary axis in rad) plus the geometric errors of the XY table. truePose() is what a direct sensor
// sees (the LCD pose in the machine frame); nominalPose()/encoderPose() is what the encoders believe.
// Fixed step dtS (all axes share it); deterministic; no allocation in step().

#include <array>
#include <cstdint>

#include "mtp/control/AxisPlant.h"
#include "mtp/control/StageGeometricErrors.h"
#include "mtp/geometry/Pose2.h"

namespace mtp {

/// Parameters: per-axis plants and the table's geometric errors.
struct XYThetaStageParams {
  AxisPlantParams x;
  AxisPlantParams y;
  AxisPlantParams theta = defaultThetaAxis();
  StageGeometricErrors errors;
  bool operator==(const XYThetaStageParams&) const = default;

  /// θ_Z rotary stage: same motor model, outputPerRad = 1/100 (100:1 worm drive), 1000 counts/rev.
  static AxisPlantParams defaultThetaAxis();
};

/// Voltages for the three drives, V.
struct StageVolts {
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;
  bool operator==(const StageVolts&) const = default;
};

/// A steppable XYθ_Z stage.
class XYThetaStage {
 public:
  explicit XYThetaStage(const XYThetaStageParams& params = {});

  /// Advances all three axes one step of dtS; returns truePose().
  Pose2 step(const StageVolts& volts);
  /// Back to rest at the given nominal pose (µm, µm, rad) and time 0.
  void reset(const Pose2& nominal = {});

  /// Table pose including geometric errors (µm, µm, rad), in the machine frame.
  Pose2 truePose() const;
  /// Error-free pose from the continuous axis states (µm, µm, rad).
  Pose2 nominalPose() const;
  /// Pose the quantized encoders report.
  Pose2 encoderPose() const;
  std::array<std::int64_t, 3> encoderCounts() const;
  double timeS() const { return timeS_; }
  const AxisPlant& axisX() const { return x_; }
  const AxisPlant& axisY() const { return y_; }
  const AxisPlant& axisTheta() const { return theta_; }
  const XYThetaStageParams& params() const { return params_; }

 private:
  XYThetaStageParams params_;
  AxisPlant x_, y_, theta_;
  double timeS_ = 0.0;
};

}  // namespace mtp
