#include "mtp/calib/MagnificationCalibration.h"

#include <Eigen/Dense>
#include <cmath>
#include <sstream>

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
      visible.message = "no estimate on a test frame: " + e.error().code + " (" + e.error().message + ")";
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
      StepPoint sp{0, 0, {}, {}};
      if (axis == 0) {
        p.stripeIndex += k * options_.stripesPerStep;
        sp.xUm = k * options_.stripesPerStep * lcd.stripePitchUm();
      } else {
        p.rowIndex += k * options_.rowsPerStep;
        sp.yUm = k * options_.rowsPerStep;  // rows; scaled by the measured V in makeReport()
      }
      stepPlacements_.push_back(p);
      steps_.push_back(sp);
    }
}

Status MagnificationCalibration::start() {
  if (options_.frames < 2) return Status::fail("bad_options", "magnification needs at least 2 frames");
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
  if (!started_) return Result<bool>::fail("not_started", "start() first");
  if (done_) return true;
  const int totalFrames = options_.frames;
  if (frameIndex_ < totalFrames) {
    rig_.tick();
    auto e = measure();
    ++frameIndex_;
    if (!e || !e->dotsMeasured) {
      ++failed_;
      if (failed_ > options_.maxFailedFraction * totalFrames + 0.5)
        return Result<bool>::fail("too_many_failed_frames", std::to_string(failed_) + " of " +
                                                                std::to_string(frameIndex_) +
                                                                " frames gave no estimate with dots" +
                                                                (e ? "" : " (last: " + e.error().message + ")"));
    } else {
      samples_.push_back({e->invMagnification, e->lcdPitchVUm, e->xPx, e->yPx, e->quality.dotResidualPx});
    }
    if (frameIndex_ == totalFrames && !options_.crossCheck) {
      done_ = true;
      rig_.showTarget(centre_);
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
    return Result<bool>::fail("cross_check_failed", "no estimate at cross-check step " +
                                                        std::to_string(stepIndex_ + 1) + ": " + e.error().message);
  sp.u.push_back(e->xPx);
  sp.v.push_back(e->yPx);
  if (static_cast<int>(sp.u.size()) >= options_.framesPerStep) {
    ++stepIndex_;
    if (stepIndex_ >= static_cast<int>(steps_.size())) {
      done_ = true;
      rig_.showTarget(centre_);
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
  if (!done_) return Result<CalibrationReport>::fail("not_finished", "the magnification calibration has not finished");
  if (samples_.size() < 2) return Result<CalibrationReport>::fail("too_few_frames", "fewer than 2 valid frames");
  return makeReport();
}

CalibrationReport MagnificationCalibration::makeReport() const {
  const Setup& s = rig_.setup();
  std::vector<double> invM, pitchV, dotRes;
  for (const auto& x : samples_) {
    invM.push_back(x.invM);
    pitchV.push_back(x.pitchV);
    dotRes.push_back(x.dotResidualPx);
  }
  const MeanSigma m = meanSigma(invM);
  const MeanSigma v = meanSigma(pitchV);
  const MeanSigma dr = meanSigma(dotRes);
  CalibrationReport r;
  r.kind = kind();
  r.result = {{"inv_magnification", m.mean},        {"lcd_pitch_v_um", v.mean},
              {"sigma_rel", m.sigma / m.mean},      {"frames", m.n},
              {"inv_magnification_sigma", m.sigma}, {"lcd_pitch_v_sigma_um", v.sigma},
              {"failed_frames", failed_},           {"nominal_inv_magnification", s.camera.invMagnification},
              {"lcd_pitch_h_um", s.lcd.pitchHUm}};
  r.summary.push_back("M⁻¹ = " + fmt(m.mean, 5) + " ± " + fmt(m.sigma, 5) + " (σ, " + std::to_string(m.n) +
                      " frames; profile had " + fmt(s.camera.invMagnification, 4) + ")");
  r.summary.push_back("V = " + fmt(v.mean, 3) + " ± " + fmt(v.sigma, 3) + " µm (H = " + fmt(s.lcd.pitchHUm, 3) +
                      " µm fixed)");
  r.summary.push_back("dot residual " + fmt(dr.mean, 4) + " px RMS; " + std::to_string(failed_) + " frames failed");

  CalibrationPlot perFrame{"M⁻¹ per frame (eq. 4.36)", "frame", "M⁻¹ − mean (×10⁻³)", {}, false};
  PlotSeries dev{"M⁻¹ residual", {}, {}, true};
  for (std::size_t i = 0; i < invM.size(); ++i) {
    dev.x.push_back(static_cast<double>(i));
    dev.y.push_back((invM[i] - m.mean) * 1e3);
  }
  perFrame.series.push_back(dev);
  r.plots.push_back(perFrame);

  if (options_.crossCheck && !steps_.empty()) {
    // Affine map LCD µm → px over the step points (+ the centre from the dot frames).
    std::vector<std::array<double, 4>> pts;  // X µm, Y µm, u, v
    MeanSigma u0 = [&] {
      std::vector<double> u;
      for (const auto& x : samples_) u.push_back(x.xPx);
      return meanSigma(u);
    }();
    MeanSigma v0 = [&] {
      std::vector<double> vv;
      for (const auto& x : samples_) vv.push_back(x.yPx);
      return meanSigma(vv);
    }();
    pts.push_back({0, 0, u0.mean, v0.mean});
    for (const auto& sp : steps_) {
      pts.push_back({sp.xUm, sp.yUm * v.mean, meanSigma(sp.u).mean, meanSigma(sp.v).mean});
    }
    Eigen::MatrixXd a(pts.size(), 3);
    Eigen::MatrixXd b(pts.size(), 2);
    for (std::size_t i = 0; i < pts.size(); ++i) {
      a.row(i) << pts[i][0], pts[i][1], 1.0;
      b.row(i) << pts[i][2], pts[i][3];
    }
    const Eigen::MatrixXd sol = a.colPivHouseholderQr().solve(b);  // 3×2: [A^T; c^T]
    const Eigen::MatrixXd res = a * sol - b;
    const double rms = std::sqrt(res.squaredNorm() / static_cast<double>(pts.size()));
    const double pxPerUmX = std::hypot(sol(0, 0), sol(0, 1));
    const double pxPerUmY = std::hypot(sol(1, 0), sol(1, 1));
    const double invMx = 1.0 / (pxPerUmX * s.camera.pixelUm);
    const double invMy = 1.0 / (pxPerUmY * s.camera.pixelUm);
    r.result["cross_check"] = {{"inv_magnification_x", invMx},
                               {"inv_magnification_y", invMy},
                               {"rel_diff_x", invMx / m.mean - 1.0},
                               {"affine_residual_rms_px", rms},
                               {"affine_px_per_um", {{sol(0, 0), sol(1, 0)}, {sol(0, 1), sol(1, 1)}}},
                               {"points", pts.size()}};
    r.summary.push_back("cross-check (stepped target, affine fit): M⁻¹ from X steps = " + fmt(invMx, 5) + " (" +
                        fmt((invMx / m.mean - 1.0) * 100, 3) + " % vs dots), from Y steps = " + fmt(invMy, 5) +
                        "; residual " + fmt(rms, 4) + " px RMS");
    CalibrationPlot steps{"Stepped target: measured vs commanded",
                          "commanded displacement (µm)",
                          "measured displacement (µm, via M⁻¹ from dots)",
                          {},
                          false};
    PlotSeries sx{"X steps", {}, {}, true}, sy{"Y steps", {}, {}, true}, ideal{"1:1", {}, {}, false};
    const double umPerPx = s.camera.pixelUm * m.mean;
    double lo = 0, hi = 0;
    for (const auto& p : pts) {
      const double du = (p[2] - u0.mean), dv = (p[3] - v0.mean);
      const double meas = std::hypot(du, dv) * umPerPx;
      if (p[1] == 0) {
        sx.x.push_back(p[0]);
        sx.y.push_back(p[0] < 0 ? -meas : meas);
      }
      if (p[0] == 0) {
        sy.x.push_back(p[1]);
        sy.y.push_back(p[1] < 0 ? -meas : meas);
      }
      lo = std::min({lo, p[0], p[1]});
      hi = std::max({hi, p[0], p[1]});
    }
    ideal.x = {lo, hi};
    ideal.y = {lo, hi};
    steps.series = {sx, sy, ideal};
    r.plots.push_back(steps);
    r.figures["cross_check"] = r.result["cross_check"];
  }
  r.profileValues = {{"optics.inv_magnification", m.mean}, {"lcd.pitch_v_um", v.mean}};
  r.figures["inv_magnification"] = {{"mean", m.mean}, {"sigma", m.sigma}, {"frames", m.n}};
  r.figures["lcd_pitch_v_um"] = {{"mean", v.mean}, {"sigma", v.sigma}};
  r.figures["dot_residual_px"] = dr.mean;
  r.figures["failed_frames"] = failed_;
  r.figures["previous_inv_magnification"] = s.camera.invMagnification;
  return r;
}

}  // namespace mtp
