#pragma once
// Two-state discrete motor model in physical coordinates x = [θ (rad), ω (rad/s)]:
//   x_{n+1} = A·x_n + B·u_{n+1}
// where u_{n+1} is the voltage held during the step (n, n+1]. For a continuous model this is the
// exact zero-order-hold discretization; for an ARX model at its own Δt it reproduces the difference
// equation of eq. 5.8 exactly with ω_n = (θ_n − θ_{n−1})/Δt.

#include <Eigen/Core>

#include "mtp/control/MotorModel.h"

namespace mtp {

/// x_{n+1} = A·x_n + B·u over one step of dtS; state [θ rad, ω rad/s].
struct StateSpace2 {
  Eigen::Matrix2d a = Eigen::Matrix2d::Identity();
  Eigen::Vector2d b = Eigen::Vector2d::Zero();
  double dtS = 0.001;
  bool operator==(const StateSpace2&) const = default;
};

/// Exact ZOH discretization of β/(s² + αs): A = e^{FΔt}, B = ∫₀^Δt e^{Fτ}dτ·G (closed form; α → 0 handled).
StateSpace2 zohDiscretize(const MotorParams& m, double dtS);
/// ARX difference equation (eq. 5.8) as a state-space in [θ, ω] coordinates at arx.dtS.
StateSpace2 arxStateSpace(const ArxParams& arx);
/// The exact discrete model of `model` at dtS: the ARX equation itself when kind == Arx and dtS equals
/// arx.dtS (within 1e-12 s), otherwise the ZOH discretization of the continuous model (ARX converted
/// through motorFromArx).
StateSpace2 discretize(const PlantModel& model, double dtS);

}  // namespace mtp
