#pragma once
// Tuning of the pose estimators (chapter 4). Defaults are the improved method; set
// dissertationMethod to run the dissertation's steps literally for comparison.

namespace mtp {

/// Which estimator runs: Method 1 (cross-hairs) or Method 2 (checker).
enum class EstimatorMethod { Crosshair, Checker };

/// Options of CrosshairEstimator / CheckerEstimator (units: image px unless named).
struct EstimatorOptions {
  EstimatorMethod method = EstimatorMethod::Crosshair;
  /// Run the dissertation's steps literally: thresholded transition centroids (eq. 4.10,
  /// Remark 4.1), y = a0 + a1·x fit by Newton-Raphson (eq. 4.23-4.29) with the pseudocode's
  /// fallback; Method 2: Prewitt + valid edges + log-parabola Gaussian (appendix C).
  bool dissertationMethod = false;
  /// Remark 4.1 low-intensity threshold above the background, DN; <0 = from the frame's noise.
  double noiseThresholdDn = -1;
  /// Newton-Raphson (eq. 4.28-4.29): iteration limit k and relative tolerance ε.
  int maxNewtonIterations = 50;
  double newtonEpsilon = 1e-12;
  /// Improved method: refinement passes (band moments + perpendicular-constrained fit).
  int refinePasses = 3;
  /// Improved method: once the centroid passes are near the lines, locate each bin of a line by
  /// matching the frame's own symmetric line profile (maximum likelihood under read + shot noise,
  /// weights μ'/v; MatchedBandProfile) instead of the band centroid; falls back to the centroid
  /// when the band's pixels do not sample the profile finely (a line within ~1e-3 rad of a pixel
  /// axis or of a low-order pixel diagonal such as 1:1 or 1:2). Static 6σ 0.33/0.32 → 0.31/0.30 µm
  /// (X/Y, 100 frames; 0.314/0.278 over 1600) at ≈ +20 % time per frame.
  /// Off by default: the lines' brightness varies along them (R/G/B stripe weights, the black
  /// matrix between stripes and rows), and at some orientations that pattern aliases onto the
  /// pixels' sub-pixel phase so that one side of the line looks brighter; the profile model
  /// (same μ in every pixel) takes that for a shift: 0.02 px at θ = 0.529 rad (shared
  /// crosshair_031; the band centroid 0.002 px there).
  bool matchedProfile = false;
  /// Shot-noise variance per DN of signal (the camera's DN per photo-electron) for the matched
  /// weights v = σ_read² + κ·signal; σ_read is measured on the frame's background.
  double shotNoiseDnPerDn = 0.25;
  /// Find the reference dots (absolute θ, M⁻¹ and V, eq. 4.31-4.36).
  bool measureDots = true;
  /// Largest optics blur (Gaussian σ, px) a valid frame may have; wider lines are refused.
  double maxBlurSigmaPx = 3.0;
  /// Largest deviation of the true M⁻¹ from the setup's value, as a fraction.
  double magnificationTolerance = 0.12;
  /// Frames with more pixels are refused (bounded time); fewer than minSidePx per side too.
  long long maxPixels = 50'000'000;
  int minSidePx = 32;
  /// Restrict the search to a window around the previous frame's estimate (closed loop).
  bool trackRoi = false;
  double roiHalfSizePx = 160;
  bool operator==(const EstimatorOptions&) const = default;
};

}  // namespace mtp
