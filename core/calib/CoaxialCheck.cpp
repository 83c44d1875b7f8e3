#include "mtp/calib/CoaxialCheck.h"
#include "mtp/calib/CalibErrc.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <sstream>

namespace mtp {
namespace {
constexpr double kPi = 3.14159265358979323846;
std::string fmt(double v, int prec) {
  std::ostringstream os;
  os.setf(std::ios::fixed);
  os.precision(prec);
  os << v;
  return os.str();
}
EstimatorConfig estimatorConfig(const Setup& s) {
  EstimatorConfig c;
  c.camera = s.camera;
  c.lcd = s.lcd;
  c.layout = s.target;
  c.options.measureDots = false;  // position only; θ is known from the mount
  return c;
}
}  // namespace

Result<CircleFit> fitCircle(const std::vector<Eigen::Vector2d>& pts) {
  if (pts.size() < 3) return Result<CircleFit>::fail(CalibErrc::BadPoints, "a circle needs at least 3 points");
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& p : pts) mean += p;
  mean /= static_cast<double>(pts.size());
  Eigen::MatrixXd a(pts.size(), 3);
  Eigen::VectorXd b(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const Eigen::Vector2d q = pts[i] - mean;  // centred for conditioning
    a.row(static_cast<Eigen::Index>(i)) << q.x(), q.y(), 1.0;
    b(static_cast<Eigen::Index>(i)) = -(q.squaredNorm());
  }
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(a);
  if (qr.rank() < 3) return Result<CircleFit>::fail(CalibErrc::BadPoints, "the points are collinear");
  const Eigen::Vector3d s = qr.solve(b);
  CircleFit f;
  f.centre = mean + Eigen::Vector2d(-s(0) / 2, -s(1) / 2);
  const double r2 = (s(0) * s(0) + s(1) * s(1)) / 4 - s(2);
  if (!(r2 > 0)) return Result<CircleFit>::fail(CalibErrc::BadPoints, "no real circle through the points");
  f.radius = std::sqrt(r2);
  double ss = 0;
  for (const auto& p : pts) ss += std::pow((p - f.centre).norm() - f.radius, 2);
  f.residualRms = std::sqrt(ss / static_cast<double>(pts.size()));
  return f;
}

CoaxialCheck::CoaxialCheck(CalibrationRig& rig, CoaxialOptions options)
    : rig_(rig), options_(options), estimator_(estimatorConfig(rig.setup())) {}

TargetPlacement CoaxialCheck::placement() const {
  TargetPlacement p = rig_.centrePlacement();
  p.stripeIndex += options_.targetOffsetStripes;
  return p;
}

std::vector<PreflightCheck> CoaxialCheck::preflight() {
  std::vector<PreflightCheck> checks;
  checks.push_back({"e-stop reset", !rig_.eStopEngaged(),
                    rig_.eStopEngaged() ? "the emergency stop is latched; reset it first" : "not engaged"});
  const bool hasStage = rig_.stage() != nullptr;
  checks.push_back(
      {"rotary camera mount", hasStage, hasStage ? rig_.stage()->describe() : "the rig has no stage drive"});
  if (hasStage)
    checks.push_back({"travel free", rig_.travel().thetaRad >= 2 * kPi,
                      "needs a full turn of the camera mount (allowed " + fmt(rig_.travel().thetaRad, 2) + " rad)"});
  checks.push_back({"angles", options_.angles >= 3,
                    options_.angles >= 3 ? std::to_string(options_.angles) + " angles" : "at least 3 angles"});
  PreflightCheck visible{"target visible", false, ""};
  if (!rig_.camera() || !rig_.targetSink()) {
    visible.message = !rig_.camera() ? "no camera" : "no target display";
  } else if (auto shown = rig_.showTarget(placement()); !shown) {
    visible.message = shown.error().message;
  } else if (auto f = rig_.capture(); !f) {
    visible.message = f.error().message;
  } else if (auto e = estimator_.estimate(f->gray); !e) {
    visible.message = "no estimate: " + e.error().message;
  } else {
    visible.ok = true;
    visible.message = "intersection at (" + fmt(e->xPx, 1) + ", " + fmt(e->yPx, 1) + ") px";
  }
  checks.push_back(visible);
  return checks;
}

Status CoaxialCheck::start() {
  if (options_.angles < 3) return Status::fail(CalibErrc::BadOptions, "the coaxial check needs at least 3 angles");
  startRad_ = rig_.read().encoder[2];
  station_ = 0;
  moving_ = true;
  moveTicks_ = settledTicks_ = 0;
  integral_ = 0;
  frames_ = 0;
  acc_.setZero();
  points_.clear();
  anglesRad_.clear();
  done_ = false;
  started_ = true;
  auto shown = rig_.showTarget(placement());
  if (!shown) return shown.error();
  return Ok{};
}

Result<bool> CoaxialCheck::moveTick(double targetRad) {
  const StageReadout r = rig_.read();
  if (r.fault()) {
    rig_.stop();
    return Result<bool>::fail(CalibErrc::DriveFault, "the drive reported a fault while turning the camera");
  }
  if (std::abs(r.encoder[2] - startRad_) > rig_.travel().thetaRad) {
    rig_.stop();
    return Result<bool>::fail(CalibErrc::TravelExceeded, "the camera mount left its allowed rotation");
  }
  const double err = targetRad - r.encoder[2];
  const double dt = rig_.controlPeriodS();
  const double raw = options_.kpVPerRad * err + integral_;
  const double v = std::clamp(raw, -options_.maxV, options_.maxV);
  if (raw == v) integral_ += options_.kiVPerRadS * err * dt;  // conditional integration (no windup)
  if (auto s = rig_.drive({0, 0, v}); !s) return s.error();
  rig_.tick();
  ++moveTicks_;
  settledTicks_ = std::abs(err) < options_.toleranceRad ? settledTicks_ + 1 : 0;
  if (settledTicks_ * rig_.controlPeriodS() >= options_.settleS) return true;  // keeps holding
  if (moveTicks_ == 1) moveDistance_ = std::abs(err);
  // Timeout grows with the distance (slew ≥ 0.3 rad/s of mount angle).
  if (moveTicks_ * rig_.controlPeriodS() > options_.moveTimeoutS + moveDistance_ / 0.3) {
    rig_.stop();
    return Result<bool>::fail(CalibErrc::MoveTimeout,
                              "the camera mount did not settle at " + fmt(targetRad * 180 / kPi, 1) + "°");
  }
  return false;
}

Result<bool> CoaxialCheck::step() {
  if (!started_) return Result<bool>::fail(CalibErrc::NotStarted, "start() first");
  if (done_) return true;
  const int n = options_.angles;
  const double target = station_ < n ? startRad_ + 2 * kPi * station_ / n : startRad_;
  if (moving_) {
    auto arrived = moveTick(target);
    if (!arrived) return arrived.error();
    if (*arrived) {
      moving_ = false;
      moveTicks_ = 0;
      if (station_ >= n) {
        rig_.stop();
        done_ = true;
        return true;
      }
    }
    return false;
  }
  // At a station: the position loop keeps holding the angle while frames are taken.
  if (auto held = moveTick(target); !held) return held.error();
  auto f = rig_.capture();
  if (!f) return f.error();
  estimator_.reset();
  auto e = estimator_.estimate(f->gray);
  if (!e)
    return Result<bool>::fail(CalibErrc::TargetLost, "no estimate at camera angle " + fmt(360.0 * station_ / n, 1) +
                                                         "°: " + e.error().message);
  acc_ += Eigen::Vector2d(e->xPx, e->yPx);
  if (++frames_ >= options_.framesPerAngle) {
    points_.push_back(acc_ / frames_);
    anglesRad_.push_back(rig_.read().encoder[2] - startRad_);
    acc_.setZero();
    frames_ = 0;
    ++station_;
    moving_ = true;
    moveTicks_ = settledTicks_ = 0;
  }
  return false;
}

double CoaxialCheck::progress() const {
  if (done_) return 1;
  return static_cast<double>(station_) / (options_.angles + 1);
}

std::string CoaxialCheck::phase() const {
  if (done_) return "done";
  if (!started_) return "to do";
  if (station_ >= options_.angles) return "returning the camera to its start angle";
  const std::string a = fmt(360.0 * station_ / options_.angles, 0) + "°";
  return (moving_ ? "turning the camera to " : "frames at ") + a + " (" + std::to_string(station_ + 1) + "/" +
         std::to_string(options_.angles) + ")";
}

void CoaxialCheck::abort() {
  rig_.stop();
  started_ = false;
}

Result<CalibrationReport> CoaxialCheck::report() const {
  if (!done_) return Result<CalibrationReport>::fail(CalibErrc::NotFinished, "the coaxial check has not finished");
  return makeReport();
}

Result<CalibrationReport> CoaxialCheck::makeReport() const {
  auto fit = fitCircle(points_);
  if (!fit) return fit.error();
  const CameraModel& cam = rig_.setup().camera;
  const Eigen::Vector2d pp = cam.principalPoint();
  const Eigen::Vector2d off = fit->centre - pp;
  CalibrationReport r;
  r.kind = kind();
  r.result = {{"axis_px", {fit->centre.x(), fit->centre.y()}},
              {"principal_point_px", {pp.x(), pp.y()}},
              {"axis_offset_px", {off.x(), off.y()}},
              {"axis_offset_um", {off.x() * cam.umPerPx(), off.y() * cam.umPerPx()}},
              {"axis_offset_norm_px", off.norm()},
              {"radius_px", fit->radius},
              {"residual_rms_px", fit->residualRms},
              {"angles", static_cast<int>(points_.size())}};
  r.summary.push_back("rotation axis at (" + fmt(fit->centre.x(), 3) + ", " + fmt(fit->centre.y(), 3) +
                      ") px; principal point (" + fmt(pp.x(), 1) + ", " + fmt(pp.y(), 1) + ")");
  r.summary.push_back("coaxial offset (" + fmt(off.x(), 3) + ", " + fmt(off.y(), 3) + ") px = (" +
                      fmt(off.x() * cam.umPerPx(), 1) + ", " + fmt(off.y() * cam.umPerPx(), 1) + ") LCD µm, |" +
                      fmt(off.norm(), 3) + "| px");
  r.summary.push_back("circle radius " + fmt(fit->radius, 2) + " px, residual " + fmt(fit->residualRms, 4) +
                      " px RMS over " + std::to_string(points_.size()) + " angles");
  CalibrationPlot plot{"Intersection traced by the rotating camera", "u (px)", "v (px)", {}, false};
  PlotSeries meas{"intersection", {}, {}, true}, circ{"fitted circle", {}, {}, false},
      axis{"rotation axis", {}, {}, true}, ppS{"principal point", {pp.x()}, {pp.y()}, true};
  for (const auto& p : points_) {
    meas.x.push_back(p.x());
    meas.y.push_back(p.y());
  }
  for (int i = 0; i <= 90; ++i) {
    const double t = 2 * kPi * i / 90;
    circ.x.push_back(fit->centre.x() + fit->radius * std::cos(t));
    circ.y.push_back(fit->centre.y() + fit->radius * std::sin(t));
  }
  axis.x.push_back(fit->centre.x());
  axis.y.push_back(fit->centre.y());
  plot.series = {meas, circ, axis, ppS};
  plot.equalAspect = true;
  r.plots.push_back(plot);
  r.profileValues["optics.rotation_axis_offset_px"] = {off.x(), off.y()};
  r.figures = r.result;
  return r;
}

}  // namespace mtp
