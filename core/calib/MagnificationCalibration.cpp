#include "mtp/calib/MagnificationCalibration.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <sstream>

#include "mtp/calib/CalibErrc.h"
#include "mtp/calib/SampleStatistics.h"

namespace mtp {
namespace {
EstimatorConfig estimatorConfig(const Setup& s) {
  EstimatorConfig c;
  c.camera = s.camera;
  c.lcd = s.lcd;
  c.layout = s.target;
  c.options.measureDots = true;
  return c;
}
// A frame's reported variance of x or y, px², floored at (10⁻⁴ px)² (a frame reporting none or an
// implausibly small one must not take all the weight of a step).
double frameVariance(double v) { return std::isfinite(v) ? std::max(v, 1e-8) : 1e-8; }

// Inverse-variance weighted mean of values with variances vars: mean = Σ x/v / Σ 1/v, its
// variance 1 / Σ 1/v.
struct WeightedMean {
  double mean = 0, var = 0;
};
WeightedMean weightedMean(const std::vector<double>& x, const std::vector<double>& vars) {
  double sw = 0, swx = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sw += 1 / vars[i];
    swx += x[i] / vars[i];
  }
  return sw > 0 ? WeightedMean{swx / sw, 1 / sw} : WeightedMean{};
}

// Weighted LS of one image coordinate c_i = a·X_i + b·Y_i + c0 (rows (X_i, Y_i, 1), weights 1/var_i):
// β = (AᵀWA)⁻¹AᵀWc, Cov β = max(1, χ²/dof)·(AᵀWA)⁻¹ with χ² = Σ r_i²/var_i, dof = n − 3.
struct AxisFit {
  Eigen::Vector3d beta = Eigen::Vector3d::Zero();
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  double chi2 = 0;
  int dof = 0;
};
AxisFit fitAxis(const Eigen::MatrixXd& a, const Eigen::VectorXd& c, const Eigen::VectorXd& var) {
  AxisFit f;
  const Eigen::VectorXd w = var.cwiseInverse();
  const Eigen::Matrix3d n = a.transpose() * w.asDiagonal() * a;
  const Eigen::Matrix3d ni = n.inverse();
  f.beta = ni * (a.transpose() * w.asDiagonal() * c);
  const Eigen::VectorXd r = a * f.beta - c;
  f.chi2 = r.cwiseProduct(r).dot(w);
  f.dof = static_cast<int>(a.rows()) - 3;
  const double scale = f.dof > 0 ? std::max(1.0, f.chi2 / f.dof) : 1.0;
  f.cov = scale * ni;
  return f;
}

std::string fmt(double v, int prec) {
  std::ostringstream os;
  os.setf(std::ios::fixed);
  os.precision(prec);
  os << v;
  return os.str();
}
}  // namespace

MagnificationCalibration::MagnificationCalibration(CalibrationRig& rig, MagnificationOptions options)
    : rig_(rig), options_(options), estimator_(estimatorConfig(rig.setup())), centre_(rig.centrePlacement()) {}

Result<PoseEstimate> MagnificationCalibration::measure() {
  auto frame = rig_.capture();
  if (!frame) return frame.error();
  return estimator_.estimate(frame->gray);
}

std::vector<PreflightCheck> MagnificationCalibration::preflight() {
  std::vector<PreflightCheck> checks;
  checks.push_back({"e-stop reset", !rig_.eStopEngaged(),
                    rig_.eStopEngaged() ? "the emergency stop is latched; reset it first" : "not engaged"});
  checks.push_back({"travel free", true, "no stage motion in this calibration"});
  const bool crosshair =
      rig_.setup().target.pattern == TargetPattern::Crosshair && rig_.setup().target.referenceElements.size() == 4;
  checks.push_back({"cross-hairs with 4 reference dots", crosshair,
                    crosshair ? "profile target is the cross-hairs with its dots"
                              : "the profile's target must be the cross-hairs with 4 reference elements"});
  PreflightCheck visible{"target visible", false, ""};
  if (!rig_.camera() || !rig_.targetSink()) {
    visible.message = !rig_.camera() ? "no camera" : "no target display";
  } else if (auto shown = rig_.showTarget(centre_); !shown) {
    visible.message = shown.error().message;
  } else {
    estimator_.reset();
    auto e = measure();
    if (!e)
      visible.message = "no estimate on a test frame: " + e.error().name() + " (" + e.error().message + ")";
    else if (!e->dotsMeasured)
      visible.message = "cross-hairs found but not the reference dots";
    else {
      visible.ok = true;
      visible.message = "intersection at (" + fmt(e->xPx, 2) + ", " + fmt(e->yPx, 2) + ") px, 4 dots";
    }
  }
  checks.push_back(visible);
  return checks;
}

void MagnificationCalibration::buildSteps() {
  stepPlacements_.clear();
  steps_.clear();
  const LcdGeometry& lcd = rig_.setup().lcd;
  const int n = std::max(1, options_.crossCheckSteps);
  for (int axis = 0; axis < 2; ++axis)
    for (int k = -n; k <= n; ++k) {
      if (axis == 1 && k == 0) continue;  // the centre is measured once
      TargetPlacement p = centre_;
      StepPoint sp{0, 0, {}, {}, {}, {}};
      if (axis == 0) {
        p.stripeIndex += k * options_.stripesPerStep;
        sp.xUm = k * options_.stripesPerStep * lcd.stripePitchUm();
      } else {
        p.rowIndex += k * options_.rowsPerStep;
        sp.yRows = k * options_.rowsPerStep;
      }
      stepPlacements_.push_back(p);
      steps_.push_back(sp);
    }
}

Status MagnificationCalibration::start() {
  if (options_.frames < 2) return Status::fail(CalibErrc::BadOptions, "magnification needs at least 2 frames");
  samples_.clear();
  failed_ = 0;
  frameIndex_ = 0;
  stepIndex_ = 0;
  done_ = false;
  started_ = true;
  buildSteps();
  estimator_.reset();
  auto shown = rig_.showTarget(centre_);
  if (!shown) return shown.error();
  return Ok{};
}

Result<bool> MagnificationCalibration::step() {
  if (!started_) return Result<bool>::fail(CalibErrc::NotStarted, "start() first");
  if (done_) return true;
  const int totalFrames = options_.frames;
  if (frameIndex_ < totalFrames) {
    rig_.tick();
    auto e = measure();
    ++frameIndex_;
    if (!e || !e->dotsMeasured) {
      ++failed_;
      if (failed_ > options_.maxFailedFraction * totalFrames + 0.5)
        return Result<bool>::fail(CalibErrc::TooManyFailedFrames, std::to_string(failed_) + " of " +
                                                                      std::to_string(frameIndex_) +
                                                                      " frames gave no estimate with dots" +
                                                                      (e ? "" : " (last: " + e.error().message + ")"));
    } else {
      samples_.push_back({e->invMagnification, e->lcdPitchVUm, e->xPx, e->yPx, frameVariance(e->covPx(0, 0)),
                          frameVariance(e->covPx(1, 1)), e->quality.dotResidualPx});
    }
    if (frameIndex_ == totalFrames && !options_.crossCheck) {
      done_ = true;
      if (auto s = rig_.showTarget(centre_); !s) return s.error();
    }
    if (frameIndex_ == totalFrames && options_.crossCheck) {
      auto shown = rig_.showTarget(stepPlacements_[0]);
      if (!shown) return shown.error();
    }
    return done_;
  }
  // Cross-check: framesPerStep frames at each stepped placement.
  StepPoint& sp = steps_[stepIndex_];
  rig_.tick();
  auto e = measure();
  if (!e)
    return Result<bool>::fail(
        CalibErrc::CrossCheckFailed,
        "no estimate at cross-check step " + std::to_string(stepIndex_ + 1) + ": " + e.error().message);
  sp.u.push_back(e->xPx);
  sp.v.push_back(e->yPx);
  sp.vu.push_back(frameVariance(e->covPx(0, 0)));
  sp.vv.push_back(frameVariance(e->covPx(1, 1)));
  if (static_cast<int>(sp.u.size()) >= options_.framesPerStep) {
    ++stepIndex_;
    if (stepIndex_ >= static_cast<int>(steps_.size())) {
      done_ = true;
      if (auto s = rig_.showTarget(centre_); !s) return s.error();
      return true;
    }
    auto shown = rig_.showTarget(stepPlacements_[stepIndex_]);
    if (!shown) return shown.error();
  }
  return false;
}

double MagnificationCalibration::progress() const {
  const int cc = options_.crossCheck ? static_cast<int>(steps_.size()) * options_.framesPerStep : 0;
  int doneFrames = frameIndex_;
  for (const auto& s : steps_) doneFrames += static_cast<int>(s.u.size());
  const int total = options_.frames + cc;
  return total > 0 ? std::min(1.0, static_cast<double>(doneFrames) / total) : 1.0;
}

std::string MagnificationCalibration::phase() const {
  if (done_) return "done";
  if (!started_) return "to do";
  if (frameIndex_ < options_.frames)
    return "reference dots: frame " + std::to_string(frameIndex_ + 1) + " / " + std::to_string(options_.frames);
  return "cross-check: step " + std::to_string(stepIndex_ + 1) + " / " + std::to_string(steps_.size());
}

void MagnificationCalibration::abort() {
  rig_.stop();
  started_ = false;
}

Result<CalibrationReport> MagnificationCalibration::report() const {
  if (!done_)
    return Result<CalibrationReport>::fail(CalibErrc::NotFinished, "the magnification calibration has not finished");
  if (samples_.size() < 2) return Result<CalibrationReport>::fail(CalibErrc::TooFewFrames, "fewer than 2 valid frames");
  return makeReport();
}

CalibrationReport MagnificationCalibration::makeReport() const {
  const Setup& s = rig_.setup();
  std::vector<double> invM, pitchV, dotRes, u0s, v0s, u0v, v0v;
  for (const auto& x : samples_) {
    invM.push_back(x.invM);
    pitchV.push_back(x.pitchV);
    dotRes.push_back(x.dotResidualPx);
    u0s.push_back(x.xPx);
    v0s.push_back(x.yPx);
    u0v.push_back(x.varX);
    v0v.push_back(x.varY);
  }
  const MeanSigma m = meanSigma(invM);
  const MeanSigma v = meanSigma(pitchV);
  const MeanSigma dr = meanSigma(dotRes);
  // Dots: standard error of the mean over the frames (the per-frame spread / √n).
  const double mSe = m.sigma / std::sqrt(static_cast<double>(m.n)), vSe = v.sigma / std::sqrt(static_cast<double>(v.n));
  CalibrationReport r;
  r.kind = kind();
  const nlohmann::json dots = {{"inv_magnification", m.mean},
                               {"inv_magnification_u_k2", 2 * mSe},
                               {"inv_magnification_sigma_per_frame", m.sigma},
                               {"lcd_pitch_v_um", v.mean},
                               {"lcd_pitch_v_u_k2_um", 2 * vSe},
                               {"lcd_pitch_v_sigma_per_frame_um", v.sigma},
                               {"frames", m.n}};
  double invMag = m.mean, invMagSe = mSe, pitchVUm = v.mean, pitchVSe = vSe;
  std::string method = "dots";

  std::vector<std::string> lines;
  if (options_.crossCheck && !steps_.empty()) {
    // Stepped lines: points (X µm, Y rows) → weighted mean (u, v) px, the centre from the dot frames.
    struct Point {
      double x, y;
      WeightedMean u, v;
    };
    std::vector<Point> pts;
    pts.push_back({0, 0, weightedMean(u0s, u0v), weightedMean(v0s, v0v)});
    for (const auto& sp : steps_)
      pts.push_back({sp.xUm, sp.yRows, weightedMean(sp.u, sp.vu), weightedMean(sp.v, sp.vv)});
    const int n = static_cast<int>(pts.size());
    Eigen::MatrixXd a(n, 3);
    Eigen::VectorXd cu(n), cv(n), wu(n), wv(n);
    for (int i = 0; i < n; ++i) {
      a.row(i) << pts[i].x, pts[i].y, 1.0;
      cu[i] = pts[i].u.mean;
      cv[i] = pts[i].v.mean;
      wu[i] = pts[i].u.var;
      wv[i] = pts[i].v.var;
    }
    const AxisFit fu = fitAxis(a, cu, wu), fv = fitAxis(a, cv, wv);
    // a_X = (β_u[0], β_v[0]) px/µm, a_Y = (β_u[1], β_v[1]) px/row; the u and v fits are independent.
    const Eigen::Vector2d aX(fu.beta[0], fv.beta[0]), aY(fu.beta[1], fv.beta[1]);
    const double nX = aX.norm(), nY = aY.norm();
    // Gradients of |a_X| and |a_Y| on (β_u, β_v): ∂|a|/∂a = a/|a|.
    Eigen::Matrix<double, 6, 1> gX = Eigen::Matrix<double, 6, 1>::Zero(), gY = gX;
    gX[0] = aX.x() / nX;
    gX[3] = aX.y() / nX;
    gY[1] = aY.x() / nY;
    gY[4] = aY.y() / nY;
    Eigen::Matrix<double, 6, 6> cov = Eigen::Matrix<double, 6, 6>::Zero();
    cov.topLeftCorner<3, 3>() = fu.cov;
    cov.bottomRightCorner<3, 3>() = fv.cov;
    // M⁻¹ = 1/(|a_X|·pixel): u(M⁻¹)/M⁻¹ = u(|a_X|)/|a_X|. V = |a_Y|/|a_X|: gradient gY/|a_X| − V·gX/|a_X|.
    const double lineInvM = 1.0 / (nX * s.camera.pixelUm);
    const double lineInvMSe = lineInvM * std::sqrt(gX.dot(cov * gX)) / nX;
    const double lineV = nY / nX;
    const Eigen::Matrix<double, 6, 1> gV = (gY - lineV * gX) / nX;
    const double lineVSe = std::sqrt(gV.dot(cov * gV));
    const Eigen::VectorXd res =
        Eigen::VectorXd((a * fu.beta - cu).array().square() + (a * fv.beta - cv).array().square());
    const double rms = std::sqrt(res.sum() / n);
    invMag = lineInvM;
    invMagSe = lineInvMSe;
    pitchVUm = lineV;
    pitchVSe = lineVSe;
    method = "stepped_lines";
    r.result["stepped_lines"] = {{"inv_magnification", lineInvM},
                                 {"inv_magnification_u_k2", 2 * lineInvMSe},
                                 {"lcd_pitch_v_um", lineV},
                                 {"lcd_pitch_v_u_k2_um", 2 * lineVSe},
                                 {"chi2_per_dof", (fu.chi2 + fv.chi2) / std::max(1, fu.dof + fv.dof)},
                                 {"affine_residual_rms_px", rms},
                                 {"px_per_um_x", {aX.x(), aX.y()}},
                                 {"px_per_row_y", {aY.x(), aY.y()}},
                                 {"points", n}};
    lines.push_back("dots (static pose, " + std::to_string(m.n) + " frames): M⁻¹ = " + fmt(m.mean, 5) + " ± " +
                    fmt(2 * mSe, 5) + ", V = " + fmt(v.mean, 3) + " ± " + fmt(2 * vSe, 3) +
                    " µm (k = 2, noise only: the panel's fixed pattern on the dots is not in it); " +
                    fmt((m.mean / lineInvM - 1.0) * 100, 3) + " % vs the stepped lines");
    lines.push_back("stepped lines: residual " + fmt(rms, 4) + " px RMS over " + std::to_string(n) +
                    " points, χ²/dof " + fmt((fu.chi2 + fv.chi2) / std::max(1, fu.dof + fv.dof), 2));
    CalibrationPlot steps{"Stepped target: measured vs commanded",
                          "commanded displacement (µm)",
                          "measured displacement (µm, via the fitted M⁻¹)",
                          {},
                          false};
    PlotSeries sx{"X steps", {}, {}, true}, sy{"Y steps", {}, {}, true}, ideal{"1:1", {}, {}, false};
    const double umPerPx = s.camera.pixelUm * lineInvM;
    double lo = 0, hi = 0;
    for (const auto& p : pts) {
      const double du = p.u.mean - pts[0].u.mean, dv = p.v.mean - pts[0].v.mean;
      const double meas = std::hypot(du, dv) * umPerPx;
      const double yUm = p.y * lineV;
      if (p.y == 0) {
        sx.x.push_back(p.x);
        sx.y.push_back(p.x < 0 ? -meas : meas);
      }
      if (p.x == 0) {
        sy.x.push_back(yUm);
        sy.y.push_back(p.y < 0 ? -meas : meas);
      }
      lo = std::min({lo, p.x, yUm});
      hi = std::max({hi, p.x, yUm});
    }
    ideal.x = {lo, hi};
    ideal.y = {lo, hi};
    steps.series = {sx, sy, ideal};
    r.plots.push_back(steps);
    r.figures["stepped_lines"] = r.result["stepped_lines"];
  } else {
    lines.push_back(
        "from the dots alone (cross-check off): their fixed error from the panel's stripe brightness "
        "(≈ 4·10⁻⁴ of M⁻¹) is not in the uncertainty; enable the cross-check for an unbiased M⁻¹");
  }
  r.result["inv_magnification"] = invMag;
  // Standard uncertainties (k = 1) and the per-frame spread of the frames, as the report reads them.
  r.result["inv_magnification_u"] = invMagSe;
  r.result["inv_magnification_sigma"] = m.sigma;
  r.result["lcd_pitch_v_sigma_um"] = v.sigma;
  r.result["inv_magnification_u_k2"] = 2 * invMagSe;
  r.result["lcd_pitch_v_um"] = pitchVUm;
  r.result["lcd_pitch_v_u_um"] = pitchVSe;
  r.result["lcd_pitch_v_u_k2_um"] = 2 * pitchVSe;
  r.result["sigma_rel"] = invMagSe / invMag;
  r.result["coverage_factor"] = 2;
  r.result["method"] = method;
  r.result["frames"] = m.n;
  r.result["failed_frames"] = failed_;
  r.result["nominal_inv_magnification"] = s.camera.invMagnification;
  r.result["lcd_pitch_h_um"] = s.lcd.pitchHUm;
  r.result["dots"] = dots;
  r.summary.push_back("M⁻¹ = " + fmt(invMag, 5) + " ± " + fmt(2 * invMagSe, 5) + " (U, k = 2; " +
                      (method == "dots" ? "dots" : "stepped lines") + "; profile had " +
                      fmt(s.camera.invMagnification, 4) + ")");
  r.summary.push_back("V = " + fmt(pitchVUm, 3) + " ± " + fmt(2 * pitchVSe, 3) +
                      " µm (k = 2; H = " + fmt(s.lcd.pitchHUm, 3) + " µm fixed)");
  for (const auto& l : lines) r.summary.push_back(l);
  r.summary.push_back("dot residual " + fmt(dr.mean, 4) + " px RMS; " + std::to_string(failed_) + " frames failed");

  CalibrationPlot perFrame{"M⁻¹ per frame from the dots (eq. 4.36)", "frame", "M⁻¹ − mean (×10⁻³)", {}, false};
  PlotSeries dev{"M⁻¹ residual", {}, {}, true};
  for (std::size_t i = 0; i < invM.size(); ++i) {
    dev.x.push_back(static_cast<double>(i));
    dev.y.push_back((invM[i] - m.mean) * 1e3);
  }
  perFrame.series.push_back(dev);
  r.plots.insert(r.plots.begin(), perFrame);

  r.profileValues = {{"optics.inv_magnification", invMag}, {"lcd.pitch_v_um", pitchVUm}};
  r.figures["inv_magnification"] = {{"value", invMag}, {"u_k2", 2 * invMagSe}, {"method", method}};
  r.figures["lcd_pitch_v_um"] = {{"value", pitchVUm}, {"u_k2", 2 * pitchVSe}};
  r.figures["dots"] = dots;
  r.figures["dot_residual_px"] = dr.mean;
  r.figures["failed_frames"] = failed_;
  r.figures["previous_inv_magnification"] = s.camera.invMagnification;
  return r;
}

}  // namespace mtp
