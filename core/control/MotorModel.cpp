// Conversions between the physical, continuous and ARX motor models (eq. 5.5, 5.9).
#include "mtp/control/MotorModel.h"

namespace mtp {

MotorParams motorFromDc(const DcMotorParams& dc) {
  const double rj = dc.resistanceOhm * dc.inertiaKgM2;
  return {(dc.resistanceOhm * dc.dampingNmS + dc.backEmfConstVS * dc.torqueConstNmPerA) / rj,
          dc.torqueConstNmPerA / rj};
}

ArxParams arxFromMotor(const MotorParams& m, double dtS) {
  // Eq. 5.9 divided by RJ: denominator 1 + Δt·α.
  const double den = 1.0 + dtS * m.alphaPerS;
  const double a2 = 1.0 / den;
  return {-(2.0 + dtS * m.alphaPerS) / den, a2, dtS * dtS * m.betaRadPerS2PerV / den, dtS};
}

MotorParams motorFromArx(const ArxParams& arx) {
  return {(1.0 / arx.a2 - 1.0) / arx.dtS, arx.b0 / (arx.a2 * arx.dtS * arx.dtS)};
}

}  // namespace mtp
