#pragma once
// Optical magnification (chapter 4, Step 3), no stage motion. Two measurements:
//  - dots: N frames of the cross-hairs with its four reference dots, each solved by the vision
//    estimator for M⁻¹ and V (eq. 4.31-4.36, H fixed from the LCD datasheet) → mean, per-frame
//    spread and the standard error of the mean. A dot is one LCD pixel whose three stripes have
//    their own brightness (the panel's mura, fixed): its centroid sits a fixed ~0.02 px off the
//    pixel's centre along LCD X, the same in every frame, so the dots' M⁻¹ and V carry a fixed
//    error of the order of 0.02 px / 48 px ≈ 4·10⁻⁴ that no number of frames averages away (on the
//    simulated panel M⁻¹ 7.6673 against 7.6641, V 294.12 against 294.0 — 8 standard errors).
//  - stepped lines (the result when crossCheck is on): the target is stepped on the LCD by known
//    stripes (X, H/3 each) and rows (Y), the intersection measured at each step; a lit stripe's
//    or row's centre does not depend on its brightness. The affine map (X µm, Y rows) → image px
//    is fitted by weighted least squares, each point the weighted mean of its frames (weights
//    1/σ² from the estimates' covariances), the fit's covariance scaled by max(1, χ²/dof) so the
//    steps' scatter (pixel phase, fixed patterns) enters the standard error. Its columns a_X
//    (px per µm) and a_Y (px per row) give M⁻¹ = 1 / (|a_X|·pixel) and V = |a_Y| / |a_X| µm.
// Uncertainties are standard errors u of the result, reported expanded with k = 2 (U = 2u).

#include <vector>

#include "mtp/calib/CalibrationProcedure.h"
#include "mtp/calib/CalibrationRig.h"
#include "mtp/vision/CrosshairEstimator.h"

namespace mtp {

/// Options of the magnification calibration.
struct MagnificationOptions {
  int frames = 50;                 ///< frames for eq. 4.36
  bool crossCheck = true;          ///< step the target and fit the affine map
  int crossCheckSteps = 2;         ///< steps each side of the centre, per axis
  int stripesPerStep = 6;          ///< X step, stripes (H/3 each)
  int rowsPerStep = 2;             ///< Y step, rows (V each)
  int framesPerStep = 3;           ///< frames averaged per step
  double maxFailedFraction = 0.1;  ///< more failed estimates than this → error
  bool operator==(const MagnificationOptions&) const = default;
};

/// The magnification procedure (see the file comment).
class MagnificationCalibration final : public CalibrationProcedure {
 public:
  MagnificationCalibration(CalibrationRig& rig, MagnificationOptions options = {});

  std::string kind() const override { return "magnification"; }
  std::string title() const override { return "Optical magnification (reference dots, eq. 4.36)"; }
  std::vector<PreflightCheck> preflight() override;
  Status start() override;
  Result<bool> step() override;
  double progress() const override;
  std::string phase() const override;
  void abort() override;
  Result<CalibrationReport> report() const override;

 private:
  struct Sample {
    double invM, pitchV, xPx, yPx, varX, varY, dotResidualPx;
  };
  struct StepPoint {
    double xUm, yRows;                 // commanded displacement: LCD X µm, LCD rows
    std::vector<double> u, v, vu, vv;  // estimates px and their variances px²
  };
  Result<PoseEstimate> measure();
  void buildSteps();
  CalibrationReport makeReport() const;

  CalibrationRig& rig_;
  MagnificationOptions options_;
  CrosshairEstimator estimator_;
  TargetPlacement centre_;
  std::vector<Sample> samples_;
  std::vector<StepPoint> steps_;
  std::vector<TargetPlacement> stepPlacements_;
  int failed_ = 0;
  int frameIndex_ = 0;  // frames taken in the current phase
  int stepIndex_ = 0;   // current cross-check step
  bool started_ = false;
  bool done_ = false;
};

}  // namespace mtp
