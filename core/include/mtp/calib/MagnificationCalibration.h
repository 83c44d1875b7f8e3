#pragma once
// Optical magnification (chapter 4, Step 3): N frames of the cross-hairs with its four reference
// dots, each solved by the vision estimator for M⁻¹ and V (eq. 4.31-4.36, H fixed from the LCD
// datasheet) → mean ± σ and per-frame residuals. Cross-check: the target is stepped on the LCD by
// known stripes (X, H/3 each) and rows (Y, V each), the intersection measured at each step, and the
// affine map LCD µm → image px fitted by least squares; its column norms give M⁻¹ again
// (independent of the dots). No stage motion.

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
    double invM, pitchV, xPx, yPx, dotResidualPx;
  };
  struct StepPoint {
    double xUm, yUm;
    std::vector<double> u, v;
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
