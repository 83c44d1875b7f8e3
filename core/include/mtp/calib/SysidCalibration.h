#pragma once
// System identification (chapter 5, "System Identification: ARX Model"): the dissertation's chirp
// (sysid chirpSignal) drives one axis open loop through the rig, the encoder angle is recorded at
// the control rate, ARX(2,1) is estimated by the same estimator as `mtp sysid` (estimateArx21,
// eq. 5.8-5.10) and validated on a held-out record (the chirp's segments in reverse order, −80 %
// amplitude) by free-run simulation (fit % = 100·(1 − NRMSE)). Amplitude is limited by the drive
// saturation and by the travel: the chirp's excursion is predicted with the profile's (or the
// default) model before any motion and the amplitude scaled down to fit. The result adds the Bode
// plot of plant × proportional controller × vision delay with its gain and phase margins.

#include <vector>

#include "mtp/calib/CalibrationProcedure.h"
#include "mtp/calib/CalibrationRig.h"
#include "mtp/control/MotorModel.h"
#include "mtp/sysid/ArxEstimator.h"
#include "mtp/sysid/Chirp.h"

namespace mtp {

/// Options of the identification.
struct SysidOptions {
  int axis = 0;                 ///< 0 = X, 1 = Y
  ChirpParams chirp;            ///< dissertation's chirp, 5 V
  double travelFraction = 0.8;  ///< predicted excursion may use this much of the travel budget
  double minAmplitudeV = 0.5;   ///< refuse when travel forces the amplitude below this
  double restS = 0.5;           ///< drive 0 between the records
  ArxEstimatorOptions estimator;
  double loopKp = 0;       ///< V/µm for the margins; 0 = the profile's controller.<axis>.kp (default 0.08)
  double loopDelayS = -1;  ///< s for the margins; <0 = 0.0167 (60 Hz vision latency)
  bool operator==(const SysidOptions&) const = default;
};

/// The identification procedure (see the file comment).
class SysidCalibration final : public CalibrationProcedure {
 public:
  SysidCalibration(CalibrationRig& rig, SysidOptions options = {});

  std::string kind() const override { return "sysid"; }
  std::string title() const override { return "System identification (chirp + ARX, eq. 5.10)"; }
  std::vector<PreflightCheck> preflight() override;
  Status start() override;
  Result<bool> step() override;
  double progress() const override;
  std::string phase() const override;
  void abort() override;
  Result<CalibrationReport> report() const override;

  /// Largest |position| (µm) the chirp `u` drives the model to, from rest.
  static double predictedExcursionUm(const ArxParams& model, const std::vector<double>& u, double outputPerRad);

 private:
  Result<CalibrationReport> makeReport() const;
  double angleRad() const;

  CalibrationRig& rig_;
  SysidOptions options_;
  double amplitudeV_ = 0;
  double predictedUm_ = 0;
  std::vector<double> chirpU_, validU_;
  std::vector<double> u_, y_, uv_, yv_;  // recorded input (V) and encoder angle (rad), estimation / validation
  std::size_t index_ = 0;
  int stage_ = 0;  // 0 chirp, 1 rest, 2 validation, 3 done
  long long restTicks_ = 0;
  double origin_ = 0;
  double maxExcursionUm_ = 0;
  bool started_ = false;
};

/// The model the profile holds for `axis` ("stage.<x|y>.arx": {a1, a2, b0, dt_s}), or eq. 5.10.
ArxParams profileArx(const Setup& setup, int axis);

}  // namespace mtp
