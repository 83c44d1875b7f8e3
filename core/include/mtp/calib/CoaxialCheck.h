#pragma once
// Principal point / coaxial check (Fig 4.2): the rotary camera mount (θ axis of the rig) turns the
// camera to K angles over a full turn while the LCD target stays still; the cross-hairs
// intersection traces a circle in the image around the point where the rotation axis Z_R crosses
// the image plane. A least-squares circle fit (algebraic, Kåsa) gives that point; its offset from
// the principal point ((W−1)/2, (H−1)/2) is the coaxial error to remove with the XYZθ_X adjustment
// stage. The target is shown off the centre so the circle has a useful radius. The θ axis is moved
// by a PI position loop on its encoder, which also holds it while the frames are taken; the camera
// mount returns to its start at the end.

#include <Eigen/Core>
#include <vector>

#include "mtp/calib/CalibrationProcedure.h"
#include "mtp/calib/CalibrationRig.h"
#include "mtp/vision/CrosshairEstimator.h"

namespace mtp {

/// Options of the coaxial check.
struct CoaxialOptions {
  int angles = 8;  ///< camera angles over a full turn
  int framesPerAngle = 2;
  int targetOffsetStripes = 45;  ///< target shown this many stripes right of the centre
  double kpVPerRad = 150;        ///< θ position loop (PI) gain, V per rad of mount angle
  double kiVPerRadS = 600;       ///< integral gain, V per rad·s (the plant is not a pure integrator:
                                 ///< eq. 5.10's rounded coefficients leave 1 + a1 + a2 ≠ 0)
  double maxV = 10;              ///< θ drive limit, V
  double toleranceRad = 3e-4;    ///< settled when |error| below this …
  double settleS = 0.1;          ///< … for this long
  double moveTimeoutS = 3;       ///< per move, plus distance / (0.3 rad/s)
  bool operator==(const CoaxialOptions&) const = default;
};

/// Circle through points: centre, radius and RMS radial residual.
struct CircleFit {
  Eigen::Vector2d centre{0, 0};
  double radius = 0;
  double residualRms = 0;
  bool operator==(const CircleFit&) const = default;
};
/// Algebraic least-squares circle (Kåsa): x² + y² + D·x + E·y + F = 0. Error CalibErrc::BadPoints for
/// fewer than 3 points or collinear points.
Result<CircleFit> fitCircle(const std::vector<Eigen::Vector2d>& points);

/// The coaxial check (see the file comment).
class CoaxialCheck final : public CalibrationProcedure {
 public:
  CoaxialCheck(CalibrationRig& rig, CoaxialOptions options = {});

  std::string kind() const override { return "coaxial"; }
  std::string title() const override { return "Principal point / coaxial check (Fig 4.2)"; }
  std::vector<PreflightCheck> preflight() override;
  Status start() override;
  Result<bool> step() override;
  double progress() const override;
  std::string phase() const override;
  void abort() override;
  Result<CalibrationReport> report() const override;

 private:
  Result<bool> moveTick(double targetRad);
  TargetPlacement placement() const;
  Result<CalibrationReport> makeReport() const;

  CalibrationRig& rig_;
  CoaxialOptions options_;
  CrosshairEstimator estimator_;
  double startRad_ = 0;
  int station_ = 0;  // current angle index; == angles → returning home
  bool moving_ = true;
  long long moveTicks_ = 0;
  long long settledTicks_ = 0;
  double integral_ = 0;
  double moveDistance_ = 0;
  int frames_ = 0;
  Eigen::Vector2d acc_{0, 0};
  std::vector<Eigen::Vector2d> points_;
  std::vector<double> anglesRad_;
  bool started_ = false;
  bool done_ = false;
};

}  // namespace mtp
