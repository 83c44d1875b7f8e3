#pragma once
// Reference dots near the cross-hairs intersection (Fig 4.8, 4.11): centroids (eq. 4.10),
// absolute θ from the layout's asymmetry, and M⁻¹, V from eq. 4.31-4.36 with H fixed.

#include <Eigen/Core>
#include <opencv2/core/mat.hpp>
#include <span>
#include <vector>

#include "mtp/base/Result.h"
#include "mtp/optics/CameraModel.h"
#include "mtp/target/LcdGeometry.h"
#include "mtp/target/TargetLayout.h"
#include "mtp/vision/ImageLine.h"

namespace mtp {

/// What the dot search knows about the frame.
struct DotSearchContext {
  CameraModel camera;  ///< nominal M⁻¹ (frames may be off by magnificationTolerance)
  LcdGeometry lcd;
  TargetLayout layout;
  double magnificationTolerance = 0.12;
  double background = 0;   ///< DN
  double threshold = 0;    ///< DN, a pixel above it may belong to a dot
  double blurSigmaPx = 1;  ///< optics blur estimate, px
  ImageLine lineX;         ///< the fitted lines, masked out of the search
  ImageLine lineY;
  double halfWidthX = 4;  ///< half-width of the masked bands, px
  double halfWidthY = 4;
};

/// Dots matched to the layout under one of the θ candidates.
struct ReferenceDotsFit {
  double theta = 0;                        ///< absolute θ in (−π, π] of the matching candidate
  std::vector<Eigen::Vector2d> centroids;  ///< image px, in layout order
  double residualPx = 0;                   ///< RMS misfit to the layout after scale + shift
  double scale = 1;                        ///< fitted image scale relative to the nominal
  double runnerUpResidualPx = 0;           ///< best misfit among the other candidates (∞: none)
};

/// Finds the layout's dots around `intersection` and picks the θ candidate they fit. Errors:
/// VisionErrc::NoDots (fewer blobs than dots, or no candidate matches every dot).
Result<ReferenceDotsFit> findReferenceDots(const cv::Mat& gray8, const Eigen::Vector2d& intersection,
                                           std::span<const double> thetaCandidates, const DotSearchContext& ctx);

/// M⁻¹ and V (eq. 4.36).
struct MagnificationFit {
  double invMagnification = 0;
  double pitchVUm = 0;
  bool operator==(const MagnificationFit&) const = default;
};

/// Eq. 4.31 (P̂ = S·R(−θ)·P) then the least squares of eq. 4.34-4.36 with H fixed. With
/// `dissertationPairs` and a 4-dot layout of two rows, exactly the four differences of eq. 4.32;
/// otherwise every dot relative to the dots' mean (same unknowns, all the information).
/// Errors: VisionErrc::BadLayout (fewer than 2 dots, or no spread in X or Y).
Result<MagnificationFit> solveMagnification(std::span<const Eigen::Vector2d> dotsPx, double theta,
                                            const CameraModel& camera, const LcdGeometry& lcd,
                                            const TargetLayout& layout, bool dissertationPairs = false);

}  // namespace mtp
