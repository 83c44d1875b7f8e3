#pragma once
// Per-frame quality record of an estimate (issue 3 item 5).

namespace mtp {

/// How well the frame supported the estimate.
struct EstimateQuality {
  int pointsLine1 = 0;       ///< points (transition centroids / line bins) on the LCD-X line
  int pointsLine2 = 0;       ///< … on the LCD-Y line
  int rejectedPoints = 0;    ///< outliers dropped from the fit
  double residualRmsPx = 0;  ///< RMS distance of the used points from the fitted lines, px
  int newtonIterations = 0;  ///< Newton-Raphson iterations (eq. 4.28) or refinement passes
  bool converged = false;    ///< eq. 4.29 met (false: pseudocode fallback used)
  int dotsFound = 0;         ///< reference dots matched
  double dotResidualPx = 0;  ///< RMS misfit of the dots to the layout (scale + shift), px
  double lineWidthPx1 = 0;   ///< RMS width (profile σ) of the LCD-X line, px
  double lineWidthPx2 = 0;   ///< … of the LCD-Y line
  double contrastDn = 0;     ///< target level minus background, DN
  double noiseDn = 0;        ///< background noise σ, DN
  bool operator==(const EstimateQuality&) const = default;
};

}  // namespace mtp
