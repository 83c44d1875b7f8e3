#pragma once
// Friction threshold (§ "Modeling and Operation at Low Speeds"): for each axis and direction the
// drive voltage is ramped from zero until motion is detected (encoder counts change, or the vision
// estimate moves), the voltage is recorded and the drive set to zero; after a rest the next ramp
// starts. N repeats per axis and direction → mean ± σ, the hysteresis between directions and the
// proposed threshold (the dissertation found 1.25 V for both axes). Directions alternate so the
// stage stays near its start; the travel budget is enforced on every tick.
// Detection lag: motion is seen a few ms after breakaway, so the recorded voltage is high by about
// ramp rate × lag (≈ 2 mV at 0.25 V/s).

#include <array>
#include <vector>

#include "mtp/calib/CalibrationProcedure.h"
#include "mtp/calib/CalibrationRig.h"
#include "mtp/vision/CrosshairEstimator.h"

namespace mtp {

/// How motion is detected.
enum class MotionDetection { Encoder, Vision };

/// Options of the friction calibration.
struct FrictionOptions {
  int repeats = 5;                 ///< ramps per axis and direction
  double rampVPerS = 0.25;         ///< ramp rate, V/s
  double maxV = 6.0;               ///< no motion below this → error CalibErrc::NoMotion
  int detectCounts = 1;            ///< encoder change that counts as motion
  double visionThresholdUm = 1.0;  ///< vision: displacement that counts as motion, µm
  double visionPeriodS = 0.02;     ///< vision: one frame every this, s
  double restS = 0.3;              ///< drive 0 between ramps, s
  std::vector<int> axes{0, 1};     ///< 0 = X, 1 = Y
  MotionDetection detection = MotionDetection::Encoder;
  bool operator==(const FrictionOptions&) const = default;
};

/// The friction-threshold procedure (see the file comment).
class FrictionCalibration final : public CalibrationProcedure {
 public:
  FrictionCalibration(CalibrationRig& rig, FrictionOptions options = {});

  std::string kind() const override { return "friction"; }
  std::string title() const override { return "Friction threshold (breakaway voltage)"; }
  std::vector<PreflightCheck> preflight() override;
  Status start() override;
  Result<bool> step() override;
  double progress() const override;
  std::string phase() const override;
  void abort() override;
  Result<CalibrationReport> report() const override;

  /// "x+", "x-", "y+", "y-" for axis 0/1 and direction ±1.
  static std::string label(int axis, int direction);

 private:
  struct Ramp {
    int axis;
    int direction;
  };
  Result<double> visionPosition(int axis);
  CalibrationReport makeReport() const;

  CalibrationRig& rig_;
  FrictionOptions options_;
  CrosshairEstimator estimator_;
  std::vector<Ramp> plan_;
  std::size_t rampIndex_ = 0;
  bool resting_ = false;
  long long restTicks_ = 0;
  long long rampTicks_ = 0;
  double volts_ = 0;
  double startEncoder_ = 0;
  double startVision_ = 0;
  std::array<double, 3> origin_{0, 0, 0};
  std::array<std::vector<double>, 4> thresholds_;  // x+, x-, y+, y-
  std::vector<double> rampTrace_;                  // last ramp: volts
  std::vector<double> rampMotion_;                 // last ramp: displacement, µm
  bool started_ = false;
  bool done_ = false;
};

}  // namespace mtp
