// Static + Coulomb + viscous friction with a Stribeck transition (Fig 6.21), in drive volts.
#include "mtp/control/Friction.h"

#include <cmath>

namespace mtp {

double frictionVolts(const FrictionParams& f, double omegaRadS) {
  if (!f.enabled || omegaRadS == 0.0) return 0.0;
  const double sgn = omegaRadS > 0 ? 1.0 : -1.0;
  const double r = f.stribeckVelocityRadS > 0 ? omegaRadS / f.stribeckVelocityRadS : 1e9;
  return sgn * (f.coulombV + (f.breakawayV - f.coulombV) * std::exp(-r * r)) + f.viscousVPerRadS * omegaRadS;
}

}  // namespace mtp
