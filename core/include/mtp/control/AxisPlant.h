#pragma once
// One simulated servo axis (chapter 5): drive saturation → friction → linear motor (ARX eq. 5.10 or
// ZOH-discretized eq. 5.5) → angle θ; output = outputPerRad·θ (L_CAM for a leadscrew axis); a
// quantized rotary encoder on the motor shaft. Fixed step dtS set at construction; step() does no
// allocation, logging or clock reads; deterministic. Not thread-safe (owned by one thread).

#include <cstdint>

#include "mtp/control/Friction.h"
#include "mtp/control/MotorModel.h"
#include "mtp/control/StateSpace2.h"

namespace mtp {

/// Rotary encoder on the motor shaft.
struct EncoderParams {
  double countsPerRev = 1000.0;  ///< counts per shaft revolution (dissertation: 1000)
  bool operator==(const EncoderParams&) const = default;
};

/// Parameters of one axis. Defaults: the dissertation's X axis (ARX eq. 5.10, L_CAM, ±12.24 V, no friction).
struct AxisPlantParams {
  PlantModel model;
  double dtS = 0.001;                      ///< step period, s
  double outputPerRad = kLcamUmPerRad;     ///< µm/rad for a leadscrew axis; rad/rad (gear ratio) for θ_Z
  double saturationV = kDriveSaturationV;  ///< |V| is clamped to this before the motor
  FrictionParams friction;
  EncoderParams encoder;
  bool operator==(const AxisPlantParams&) const = default;
};

/// A steppable servo axis.
class AxisPlant {
 public:
  explicit AxisPlant(const AxisPlantParams& params = {});

  /// Applies `volts` (clamped to ±saturationV) for one step of dtS; returns the new output position.
  double step(double volts);
  /// Resets to rest at shaft angle `angleRad`.
  void reset(double angleRad = 0.0);

  double angleRad() const { return x_(0); }                         ///< shaft angle θ, rad
  double velocityRadS() const { return x_(1); }                     ///< shaft velocity, rad/s
  double position() const { return params_.outputPerRad * x_(0); }  ///< output units (µm or rad)
  double positionUm() const { return position(); }                  ///< same as position() for a linear axis
  std::int64_t encoderCounts() const;                               ///< floor(θ·countsPerRev/2π)
  double encoderAngleRad() const;                                   ///< encoderCounts()·2π/countsPerRev
  double encoderPosition() const { return params_.outputPerRad * encoderAngleRad(); }
  double appliedVolts() const { return appliedV_; }  ///< voltage after saturation, last step
  bool saturated() const { return saturated_; }      ///< last step's command was clamped
  bool stuck() const { return stuck_; }              ///< held by static friction
  const AxisPlantParams& params() const { return params_; }
  const StateSpace2& discreteModel() const { return ss_; }

 private:
  AxisPlantParams params_;
  StateSpace2 ss_;
  Eigen::Vector2d x_ = Eigen::Vector2d::Zero();
  double appliedV_ = 0.0;
  bool saturated_ = false;
  bool stuck_ = true;
};

}  // namespace mtp
