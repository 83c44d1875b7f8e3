#pragma once
// Physical geometry of the LCD that shows the dynamic target (DESIGN.md "Conventions").
// LCD frame (X, Y) in µm: X right, Y down, origin at the top-left corner of LCD pixel (0, 0).
// Stripe k of pixel i (k = 0, 1, 2 left to right) covers [iH + kH/3, iH + (k+1)H/3].

#include <string>

namespace mtp {

/// Colour of the left, middle and right stripe of an LCD pixel.
enum class SubpixelOrder { RGB, BGR };

/// Dot pitch, stripe order, black matrix and resolution of an LCD.
struct LcdGeometry {
  double pitchHUm = 294.0;  ///< horizontal dot pitch H, µm
  double pitchVUm = 294.0;  ///< vertical dot pitch V, µm
  SubpixelOrder order = SubpixelOrder::RGB;
  double stripeFill = 0.8;  ///< emitting fraction of a stripe's width (rest is black matrix)
  double rowFill = 0.85;    ///< emitting fraction of a row's height
  int columns = 1280;       ///< LCD pixels across
  int rows = 1024;          ///< LCD pixels down

  double stripePitchUm() const { return pitchHUm / 3.0; }
  /// X of the centre line of absolute stripe s (s = 3·column + k), µm.
  double stripeCenterXUm(double s) const { return (s + 0.5) * stripePitchUm(); }
  /// X of the left edge of absolute stripe s, µm.
  double stripeLeftXUm(double s) const { return s * stripePitchUm(); }
  /// Y of the centre line of LCD row r, µm.
  double rowCenterYUm(double r) const { return (r + 0.5) * pitchVUm; }
  /// Y of the top edge of LCD row r, µm.
  double rowTopYUm(double r) const { return r * pitchVUm; }
  bool operator==(const LcdGeometry&) const = default;
};

/// "RGB" / "BGR".
std::string toString(SubpixelOrder o);

}  // namespace mtp
