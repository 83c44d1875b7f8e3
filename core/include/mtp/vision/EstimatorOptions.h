#pragma once
// Tuning of the pose estimators (chapter 4). Defaults are the improved method; set
// dissertationMethod to run the dissertation's steps literally for comparison.

namespace mtp {

/// Which estimator runs: Method 1 (cross-hairs), Method 2 (checker) or the dense grid (GridEstimator).
enum class EstimatorMethod { Crosshair, Checker, Grid };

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
  /// Improved method: once the band passes are near the lines, locate each bin of a line by
  /// matching the frame's own symmetric line profile times the line's brightness along itself
  /// ((1 + α)·g(φ)·μ(d), α free per bin, φ the along-line LCD phase from the nominal pitch and
  /// M⁻¹; maximum likelihood under read + shot noise; MatchedBandProfile) instead of the band
  /// estimate; falls back to it when the band's pixels do not sample the profile finely (a line
  /// within ~1e-3 rad of a pixel axis or of a low-order pixel diagonal such as 1:1 or 1:2).
  /// Static 6σ 0.322 / 0.294 µm (400 frames; centroid 0.324 / 0.321; Cramér-Rao bound of the lit
  /// stripe alone 0.303 in X); held-out seed 555 RMS / max 0.0040 / 0.013 px (centroid 0.0047 /
  /// 0.019). Off by default: against the model profile below it is 8 % better in 6σ X where M⁻¹
  /// is far off the nominal (held-out-style resolution pose of seed 5150, M⁻¹ −8 %: 0.332 against
  /// 0.358 µm), worse elsewhere on the same held-out set (max 0.022 against 0.015 px, θ max
  /// 0.0054° against 0.0024°, rotation sweep 0.0015° against 0.0004°), and it needs fine sampling.
  bool matchedProfile = false;
  /// Improved method: once the band passes are near the lines (and where the matched profile is
  /// off or refuses), locate each bin by the same maximum-likelihood fit with a model profile
  /// instead of the measured one: a box of the line's width blurred by a Gaussian (width and blur
  /// from the band widths; MatchedBandProfile's parametric mode). Its weights are smooth on the
  /// pixel scale, so the estimate is continuous in the sub-pixel phase, also on a pixel axis; the
  /// band centroid's hard band edges lock it to the pixel grid there. Off: the band centroid.
  bool modelProfile = true;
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
