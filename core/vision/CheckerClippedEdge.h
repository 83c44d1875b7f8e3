#pragma once
// Private to core/vision: the stripe-direction edge of a checker whose lit quadrants clip at 255
// (CheckerEstimator, improved Method 2), from the unclipped feet of the edge's two halves.
//
// Physics (SyntheticCamera / TargetRasterizer). The stripe-direction edge e is a stripe boundary:
// on one half of the edge the lit side starts with stripe k₀ (weight α, then β, γ, α, …), on the
// other half it ends with stripe k₀ − 1 (weight γ, then β, α, γ, …); stripes are centred in their
// thirds s = P/3 with emitting fraction f. Across the edge (d along the edge normal, px) the light
// of a pixel is
//   I(d, a) = D + R(a)·Σ_j A_j·[Φ((u − (j + (1−f)/2)·s)/σ) − Φ((u − (j + (1+f)/2)·s)/σ)] ∗ Π,
// u = ±(d − e) into the lit side, A_j the weight sequence above × gain, Π the pixel aperture
// projected on the normal (box(|cos φ|) ∗ box(|sin φ|)), R(a) the rows' blurred aperture (fill f_r,
// boundaries at multiples of the row period from the corner) over its mean. Clipping flattens
// the lit side, and the kernel's equivalent step then depends on α/γ (the two stripes next to e:
// the halves bloom by different amounts), which the lit interior no longer shows. The feet of
// both halves below clipping still follow I exactly, with one e and one σ: fitting them (D, α, β,
// γ linear; e, σ by Gauss–Newton, variable projection) gives e free of the weights.
// Data: per half, bins of 1/4 px in d from the dark end up to the first bin holding a pixel at
// 255 or with a mean above 75 % of the way to 255 (the row phases' peaks stay ≤ 1/f_r ≈ 1.18 × the
// mean: the rest is linear in the light); each bin's model takes the mean R of its pixels' row
// phases (the pixel grid can beat with the rows); bins are averaged over 1 px in d, the model
// likewise, so structure at the pixel pitch (a PSF applied on the pixel grid) drops out.
// The row period itself comes from the same feet: (I − D)/(Ī(d) − D) − 1 = R(a) − 1 there.
//
// When the feet show only the bottom of the rise (strong clipping), e trades against α and γ; the
// weights are then measured on the row edge's feet, where the rows' light below clipping still
// shows them along the edge, and the fit is repeated with (α, β, γ) ∝ those (stripeWeightsFromRowFeet).
// Own renders (gain 120–1400, σ 0.5–1.8 px, M⁻¹ ±10 %, any angle; 220 clipped frames): corner
// 0.107 px RMS with the kernel and half-step removal alone → 0.026 px; M⁻¹ to ~0.05 %.

#include <Eigen/Core>
#include <opencv2/core/mat.hpp>
#include <string>

namespace mtp::detail {

struct ClippedEdgeInput {
  Eigen::Vector2d x0 = Eigen::Vector2d::Zero();  ///< a point of the current edge line (the corner)
  Eigen::Vector2d n = Eigen::Vector2d::UnitX();  ///< unit normal of the stripe-direction edge
  double exclusion = 10;              ///< |along-edge distance from x0| below this is left out (corner, dots), px
  double periodPx = 7;                ///< LCD pitch H along n, px (used when the row period is not measured)
  double pitchHUm = 0, pitchVUm = 0;  ///< LCD pitches (µm); 0: do not measure the row period
  double umPerPxNominal = 0;          ///< nominal LCD µm per image px
  double pitchTolerance = 0.12;       ///< search the row period within ± this fraction
  double stripeFill = 0.8;            ///< emitting fraction of a stripe's width
  double sigmaPx = 1;                 ///< starting optics blur σ, px
  double maxSigmaPx = 3;              ///< fits beyond this are refused
  double rowFill = 0.85;              ///< emitting fraction of a row's height (the rows' profile along the edge)
};

struct ClippedEdgeFit {
  bool ok = false;
  std::string why;
  double offsetPx = 0;           ///< the edge lies at x0 + offsetPx·n
  double offsetSigmaPx = 0;      ///< σ of offsetPx from the fit's information and residuals, px
  double umPerPx = 0;            ///< LCD µm per image px from the row period along the edge (0: not measured)
  double sigmaPx = 0;            ///< fitted σ (optics and pixel aperture), px
  double rmsDn = 0;              ///< fit residual RMS of the bin means, DN
  int bins = 0;                  ///< bins used (both halves)
  bool weightsMeasured = false;  ///< the final fit used the stripe weights from the row edge's feet
  Eigen::Vector3d stripeWeights = Eigen::Vector3d::Ones();  ///< (α, β, γ) over their mean, when measured
};

ClippedEdgeFit fitClippedStripeEdge(const cv::Mat& gray8, const ClippedEdgeInput& in);

}  // namespace mtp::detail
