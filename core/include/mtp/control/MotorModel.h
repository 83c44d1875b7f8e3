#pragma once
// Per-axis servo models of chapter 5: the DC motor from physical parameters (eq. 5.3, reduced to the
// second-order eq. 5.5), its continuous form θ(s)/V(s) = β/(s² + αs), and the ARX(2,1) form of
// eq. 5.8-5.10, with the conversions of eq. 5.9 both ways. Units: rad, s, V.

namespace mtp {

/// Leadscrew factor L_CAM = 1000/8π µm/rad (chapter 5, "System Integration").
inline constexpr double kLcamUmPerRad = 1000.0 / (8.0 * 3.14159265358979323846);
/// Drive saturation of the experimental servo amplifiers, V (Fig 6.25).
inline constexpr double kDriveSaturationV = 12.24;

/// ARX(2,1) model [1 + a1 z⁻¹ + a2 z⁻²] θ(z) = b0 V(z) at sample period dtS (eq. 5.8). Defaults: eq. 5.10.
struct ArxParams {
  double a1 = -1.91913;
  double a2 = 0.919123;
  double b0 = 0.000892098;
  double dtS = 0.001;
  bool operator==(const ArxParams&) const = default;
};

/// Continuous second-order motor θ(s)/V(s) = β/(s² + α·s) (eq. 5.5 normalised by RJ).
struct MotorParams {
  double alphaPerS = 88.0;          ///< α = (Rb + KbKt)/(RJ), 1/s
  double betaRadPerS2PerV = 970.6;  ///< β = Kt/(RJ), rad/(s²·V)
  bool operator==(const MotorParams&) const = default;
};

/// Physical DC-motor parameters of eq. 5.3 / Table 5.1 (SI units).
struct DcMotorParams {
  double resistanceOhm = 1.0;      ///< R
  double inductanceH = 0.0;        ///< L (neglected by eq. 5.5)
  double inertiaKgM2 = 1.0;        ///< J
  double dampingNmS = 0.0;         ///< b
  double torqueConstNmPerA = 1.0;  ///< K_t
  double backEmfConstVS = 1.0;     ///< K_b
  bool operator==(const DcMotorParams&) const = default;
};

/// Reduced model of eq. 5.5: α = (Rb + KbKt)/(RJ), β = Kt/(RJ).
MotorParams motorFromDc(const DcMotorParams& dc);
/// Eq. 5.9 (backward Euler): a2 = 1/(1 + αΔt), a1 = −1 − a2, b0 = βΔt²·a2.
ArxParams arxFromMotor(const MotorParams& m, double dtS);
/// Inverse of eq. 5.9 using a2 and b0: α = (1/a2 − 1)/Δt, β = b0/(a2·Δt²). (a1 is implied = −1 − a2.)
MotorParams motorFromArx(const ArxParams& arx);

/// Which form defines a plant: the ARX difference equation (exact at its own Δt) or the continuous model.
enum class PlantModelKind { Arx, Continuous };

/// A linear per-axis motor model, angle out (rad) per volt in.
struct PlantModel {
  PlantModelKind kind = PlantModelKind::Arx;
  ArxParams arx;      ///< used when kind == Arx
  MotorParams motor;  ///< used when kind == Continuous
  bool operator==(const PlantModel&) const = default;
};

}  // namespace mtp
