#pragma once
// Camera & target check (chapter 4, "The Intensity Format and Target Geometry on LCD"): the
// cross-hairs is shown white on black and then black on white; for each, a few frames give the
// histogram, the saturated fraction and the contrast of eq. 4.8,
//   C = (I_max − I_min)/(I_max + I_min)·100 %,
// with I_max/I_min the target and background levels: the background is the frame's median, the
// target the extreme level across the vertical line (one RGB stripe column) sampled away from the
// intersection and dots at the position found on the white-on-black frames (fallback: 99.9th /
// 0.1st percentiles), as Table 4.1 compares them (dissertation: 84.7 % white target vs 65.4 %
// black target). Focus: the fitted line width (profile σ, px, from the
// estimator's quality record) and the variance of the Laplacian. Proposes the polarity with the
// higher contrast. No stage motion; the original layout is shown again at the end.

#include <array>
#include <string>
#include <vector>

#include "mtp/calib/CalibrationProcedure.h"
#include "mtp/calib/CalibrationRig.h"
#include "mtp/vision/CrosshairEstimator.h"

namespace mtp {

/// Pixels at or above this grey level count as saturated, DN (8-bit frames).
inline constexpr int kSaturatedLevelDn = 250;

/// Options of the camera & target check.
struct CameraTargetOptions {
  int framesPerPolarity = 3;
  double maxSaturatedFraction = 0.01;  ///< more saturated pixels than this → "reduce exposure"
  double minTargetDn = 80;             ///< target level below this → "increase exposure"
  bool operator==(const CameraTargetOptions&) const = default;
};

/// The exposure verdict of the check (and of the live camera view): "saturated: reduce exposure or
/// LCD brightness" when more than options.maxSaturatedFraction of the pixels are ≥ kSaturatedLevelDn,
/// else "dim: increase exposure" when the target level is below options.minTargetDn, else "ok".
std::string exposureVerdict(double saturatedFraction, double targetDn, const CameraTargetOptions& options = {});

/// The camera & target check (see the file comment).
class CameraTargetCheck final : public CalibrationProcedure {
 public:
  CameraTargetCheck(CalibrationRig& rig, CameraTargetOptions options = {});

  std::string kind() const override { return "camera_target"; }
  std::string title() const override { return "Camera & target (exposure, contrast eq. 4.8, focus)"; }
  std::vector<PreflightCheck> preflight() override;
  Status start() override;
  Result<bool> step() override;
  double progress() const override;
  std::string phase() const override;
  void abort() override;
  Result<CalibrationReport> report() const override;

  /// Eq. 4.8 in percent.
  static double contrastPercent(double iMax, double iMin);

 private:
  struct Polarity {
    std::array<double, 256> histogram{};
    int frames = 0;
    double lineSigmaPx = 0;
    double laplacianVar = 0;
    int estimates = 0;
    double lineLevel = 0;  // sum of the vertical line's extreme levels
    int lineSamples = 0;
  };
  Status showPolarity(int p);
  CalibrationReport makeReport() const;

  CalibrationRig& rig_;
  CameraTargetOptions options_;
  CrosshairEstimator estimator_;
  TargetLayout original_;
  std::array<Polarity, 2> pol_;  // 0 white on black, 1 black on white
  int current_ = 0;
  bool haveLine_ = false;
  std::array<double, 3> line_{0, 0, 0};  // intersection u, v (px) and θ from the white-on-black frames
  bool started_ = false;
  bool done_ = false;
};

}  // namespace mtp
