#pragma once
// Private to core/vision: what the LCD texture inside the lit checker quadrants tells about the
// frame (CheckerEstimator, improved Method 2): the real LCD pitch in the image (so M⁻¹), the
// system MTF, and the shift of the stripe-direction edge caused by the unequal stripe weights.
//
// Physics. The corner is the left edge e of a stripe and the top edge of a row (TargetRasterizer).
// A lit half-plane p(y)·H(e − y), p periodic with the pixel pitch P (three stripes of weights w₀,
// w₁, w₂ from e on, centred in their thirds), has its equivalent step (what CheckerEdgeKernel
// measures) at e + b with b = centroid of p over [e − P, e] − (e − P/2) (the same for the half-plane
// lit on the other side). With p's Fourier coefficients a_n about e,
//   b = P/(π m) · Σ_n Im(a_n)/n = P·(w₂ − w₀)/(3·Σw),
// and for three stripes Im(a_n) ∝ ±S(n)·Im(a₁), so b = 2P/(3√3·sinc(π f_s/3)) · Im(a₁/m), f_s the
// stripe fill. The image shows a₁ through the optics: â₁ = H·a₁ (H: Gaussian PSF × pixel aperture
// MTF at 1/P). H is measured on the rows, whose black matrix (row fill f_r, rows symmetric about
// their centres, so b = 0 for the row edge) gives |â₁|/m = H_Y·|sinc(π f_r)|; the PSF σ from H_Y
// gives H_X. Rows carry no such bias: only the edge along the stripes is corrected. Nothing here is
// fitted to data: stripe/row fills and pitches come from the LcdGeometry.

#include <Eigen/Core>
#include <opencv2/core/mat.hpp>
#include <string>

#include "mtp/target/LcdGeometry.h"

namespace mtp::detail {

/// Inputs: two perpendicular lines through x0, A along tA and B along tB = tA rotated +90°.
struct CheckerTextureInput {
  Eigen::Vector2d x0 = Eigen::Vector2d::Zero();
  Eigen::Vector2d tA = Eigen::Vector2d::UnitX();
  /// Hint: the LCD X axis is along ±tA (so the stripe-direction edge, along LCD Y, is line B).
  /// The texture decides (CheckerTexture::lcdXAlongA).
  bool lcdXAlongA = true;
  /// Lit quadrants are those with sign(tA·r) == sign(tB·r), r = p − x0.
  bool litSameSign = true;
  double umPerPxNominal = 1;
  /// Nearest distance of the analysed windows from the lines (edges, corner, reference dots), px.
  double marginPx = 10;
  /// > 0: the LCD µm per px roughly known (search ±1.5 % about it; the axes stay as hinted).
  double knownUmPerPx = 0;
  /// Pixel step of the window scan (2: a quarter of the pixels, enough for pitch and axes).
  int pixelStep = 1;
  /// Search the pitch within ± this fraction of the nominal.
  double pitchTolerance = 0.12;
  /// The stripe-direction line sits at e + shiftScale·b (1: the kernel's full band; < 1: a band
  /// that truncates the stripe-asymmetric transition, see stripeShiftScale).
  double shiftScale = 1;
};

/// What the texture gave; shiftPx is 0 when !ok.
struct CheckerTexture {
  bool ok = false;
  std::string why;               ///< why no correction (when !ok)
  bool pitchMeasured = false;    ///< the row harmonic was found (umPerPx, periods, MTF valid)
  double umPerPx = 0;            ///< measured LCD µm per image px (row pitch / row period)
  double periodXPx = 0;          ///< LCD pitch H in the image, px
  double periodYPx = 0;          ///< LCD pitch V in the image, px
  double mtfX = 0, mtfY = 0;     ///< system MTF at 1/P along LCD X and Y
  double blurSigmaPx = 0;        ///< Gaussian PSF σ implied by mtfY, px
  double darkDn = 0, litDn = 0;  ///< mean levels of the dark and lit windows
  double saturatedFraction = 0;  ///< lit-window pixels at 255
  bool lcdXAlongA = true;        ///< the LCD X axis is along ±tA (from the texture)
  /// |phase − π| (rad) of the first harmonic about the line of the LCD-Y axis (rows: ≈ 0) and of
  /// the LCD-X axis (stripes: the weights' asymmetry), see measureCheckerTexture.
  double rowPhaseCost = 0, stripePhaseCost = 0;
  /// With knownUmPerPx (the axes kept as hinted): the hinted LCD-X axis looks like the rows.
  bool axesContradicted = false;
  double shiftSigmaPx = 0;                        ///< σ of shiftPx from the texture's noise, px
  double shiftPx = 0;                             ///< move the stripe-direction edge by this along its normal nX
  Eigen::Vector2d nX = Eigen::Vector2d::UnitX();  ///< that normal (±LCD X in the image)
};

/// Measures period, MTF and the stripe-weight shift from the lit quadrants of an 8-bit frame.
/// With `periodOnly` the shift is not computed (first pass, lines still coarse).
CheckerTexture measureCheckerTexture(const cv::Mat& gray8, const LcdGeometry& lcd, const CheckerTextureInput& in,
                                     bool periodOnly);

}  // namespace mtp::detail
