#pragma once
// The dense grid target's estimator (issue 18 item 5; the pattern: docs/grid-target.md): the
// lattice's phase over the whole frame, the L locator for the integer period and θ modulo 2π.
// Thread: one instance per thread (reuses its buffers).
//
// Method (docs/grid-target.md "Estimator"):
//  1. Coarse lattice: the Hann-windowed spectrum of the 2×2-binned frame; its strongest peak in the
//     annulus |f| = M⁻¹·pixel_um/(3H) · (1 ± magnificationTolerance) and the peak 90° from it are
//     the fundamentals of the two line families (the rows' is ≈ 2.5× the stripes': LCD Y).
//  2. Phase folding: every pixel p has the lattice phases φ = G·(p − p̄) + c (cycles; G's rows are
//     the two frequency vectors). On each of 4×4 tiles the pixels are folded into 128 phase bins per
//     axis (weighted means of level and phase), and a Fourier series of order 12 is fitted to the
//     bins. A line family's profile is symmetric about its line centre (a single stripe along X, a
//     row along Y, whatever the stripe weights), so its harmonics are C_n = a_n·e^{−2πi·n·δ} with
//     real a_n: δ (the tile's phase offset) is the maximum-likelihood fit of that symmetric series
//     to the bins (started from the harmonics' phases). Along X the harmonics n ≡ 0 (mod 3) are
//     fitted free: the rows' own R/G/B structure repeats every LCD pixel.
//     The X fold weighs a pixel by the vertical lines' modulation left at its φy over its variance
//     (σ_bg² + κ·level), the Y fold likewise: weights that depend only on the other phase keep
//     every bin's mean unbiased.
//  3. The tiles' offsets δ_t = Δc + ΔG·(p_t − p̄) (weighted least squares) correct c and G; passes
//     repeat until the correction is below 2e-3 cycles over the frame (at most 4; the first one,
//     for the coarse lattice, on every second pixel and row).
//  4. Locator: after the first pass, the mean level at the centres of the cells in the frame; the
//     three cells that stand out form the L; with the mirror flag it fixes which lattice axis is
//     LCD X, both signs and the integer period. The locator's 2×2 cells are left out of later passes.
// Covariance: the tiles' δ covariances (scaled by the fits' χ²/dof when above 1) through the
// regression and the map (c, G) → (reference point, θ).

#include <Eigen/Core>
#include <opencv2/core/mat.hpp>
#include <vector>

#include "mtp/base/Result.h"
#include "mtp/vision/EstimateOverlay.h"
#include "mtp/vision/EstimatorConfig.h"
#include "mtp/vision/PoseEstimate.h"

namespace mtp {

/// Reference intersection (stripe s0 centre × row r0 centre) and absolute θ of a grid frame.
class GridEstimator {
 public:
  explicit GridEstimator(EstimatorConfig config);
  /// Errors: VisionErrc::TooSmall / TooLarge (frame size), BadLayout (the layout is not the grid),
  /// Saturated (more than 30 % of the pixels at 255: more than the lit lattice; clipped
  /// line tops stay symmetric and are used), NoTarget (no lattice peak in the spectrum, or
  /// too few tiles fit), AmbiguousPeriod (the locator is not in the frame, not one L of three cells,
  /// or contradicts the lattice's axes), FitFailed (the phase fit does not converge).
  /// PoseEstimate: θ absolute; invMagnification from the lattice's period (dotsMeasured false);
  /// covPx / sigma as documented there; quality: pointsLine1/2 = tiles used per axis,
  /// residualRmsPx = RMS of the tiles' offsets about the fitted lattice, newtonIterations =
  /// passes, dotsFound = locator cells (3), lineWidthPx1/2 = the lattice periods along X / Y (px).
  Result<PoseEstimate> estimate(const cv::Mat& gray8, EstimateOverlay* overlay = nullptr);
  const EstimatorConfig& config() const { return config_; }

 private:
  EstimatorConfig config_;
  cv::Mat work_, small_, spectrum_, window_;
  std::vector<double> folds_;
};

}  // namespace mtp
