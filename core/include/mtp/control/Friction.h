#pragma once
// Friction of one axis, expressed as the equivalent drive voltage it absorbs (§ "Modeling and
// Operation at Low Speeds", Fig 6.21: static + Coulomb + viscous, with a Stribeck transition).
//   F(ω) = sign(ω)·[V_C + (V_S − V_C)·exp(−(|ω|/ω_S)²)] + k_v·ω,   at rest the axis sticks while |V| ≤ V_S.

namespace mtp {

/// Friction parameters in volts of drive (the linear model's own damping is not included here).
struct FrictionParams {
  bool enabled = false;
  double breakawayV = 1.25;           ///< V_S: static friction / breakaway threshold (dissertation: 1.25 V)
  double coulombV = 1.0;              ///< V_C: kinetic (Coulomb) friction
  double viscousVPerRadS = 0.0;       ///< k_v: extra viscous term, V per rad/s
  double stribeckVelocityRadS = 0.5;  ///< ω_S: Stribeck velocity, rad/s
  bool operator==(const FrictionParams&) const = default;
};

/// F(ω) in volts for a moving axis (ω ≠ 0); 0 when friction is disabled or ω == 0.
double frictionVolts(const FrictionParams& f, double omegaRadS);

}  // namespace mtp
