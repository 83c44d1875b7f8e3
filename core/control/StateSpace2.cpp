// Exact discretizations of the two-state motor model.
#include "mtp/control/StateSpace2.h"

#include <cmath>

namespace mtp {

StateSpace2 zohDiscretize(const MotorParams& m, double dtS) {
  const double a = m.alphaPerS, h = dtS;
  // φ1 = ∫₀ʰ e^{−ατ}dτ = (1 − e^{−αh})/α ; φ2 = ∫₀ʰ φ1(τ)dτ = (h − φ1)/α (series for small αh).
  double phi1, phi2;
  if (std::abs(a * h) < 1e-5) {
    phi1 = h - a * h * h / 2.0;
    phi2 = h * h / 2.0 - a * h * h * h / 6.0;
  } else {
    phi1 = -std::expm1(-a * h) / a;
    phi2 = (h - phi1) / a;
  }
  StateSpace2 ss;
  ss.a << 1.0, phi1, 0.0, std::exp(-a * h);
  ss.b << m.betaRadPerS2PerV * phi2, m.betaRadPerS2PerV * phi1;
  ss.dtS = h;
  return ss;
}

StateSpace2 arxStateSpace(const ArxParams& arx) {
  // θ_{n+1} = −a1·θ_n − a2·θ_{n−1} + b0·u with θ_{n−1} = θ_n − Δt·ω_n and ω_{n+1} = (θ_{n+1} − θ_n)/Δt.
  const double h = arx.dtS, s = -arx.a1 - arx.a2;
  StateSpace2 ss;
  ss.a << s, arx.a2 * h, (s - 1.0) / h, arx.a2;
  ss.b << arx.b0, arx.b0 / h;
  ss.dtS = h;
  return ss;
}

StateSpace2 discretize(const PlantModel& model, double dtS) {
  if (model.kind == PlantModelKind::Arx) {
    if (std::abs(dtS - model.arx.dtS) < 1e-12) return arxStateSpace(model.arx);
    return zohDiscretize(motorFromArx(model.arx), dtS);
  }
  return zohDiscretize(model.motor, dtS);
}

}  // namespace mtp
