#include "mtp/calib/FrictionCalibration.h"

#include <cmath>
#include <sstream>

#include "mtp/calib/CalibErrc.h"
#include "mtp/calib/SampleStatistics.h"
#include "mtp/control/MotorModel.h"

namespace mtp {
namespace {
int slot(int axis, int direction) { return axis * 2 + (direction > 0 ? 0 : 1); }
std::string fmt(double v, int prec) {
  std::ostringstream os;
  os.setf(std::ios::fixed);
  os.precision(prec);
  os << v;
  return os.str();
}
// One encoder count in axis units (µm per count for a leadscrew axis): 2π·L_CAM / counts per rev,
// counts per rev from the profile's "stage.encoder_counts_per_rev" (default 1000, chapter 5).
double encoderCountUm(const Setup& s) {
  const double cpr = s.stage.encoderCountsPerRev.value_or(1000.0);
  return 2.0 * 3.14159265358979323846 * kLcamUmPerRad / cpr;
}
EstimatorConfig estimatorConfig(const Setup& s) {
  EstimatorConfig c;
  c.camera = s.camera;
  c.lcd = s.lcd;
  c.layout = s.target;
  c.options.measureDots = false;
  return c;
}
}  // namespace

std::string FrictionCalibration::label(int axis, int direction) {
  return std::string(axis == 0 ? "x" : "y") + (direction > 0 ? "+" : "-");
}

FrictionCalibration::FrictionCalibration(CalibrationRig& rig, FrictionOptions options)
    : rig_(rig), options_(std::move(options)), estimator_(estimatorConfig(rig.setup())) {}

std::vector<PreflightCheck> FrictionCalibration::preflight() {
  std::vector<PreflightCheck> checks;
  checks.push_back({"e-stop reset", !rig_.eStopEngaged(),
                    rig_.eStopEngaged() ? "the emergency stop is latched; reset it first" : "not engaged"});
  const bool hasStage = rig_.stage() != nullptr;
  checks.push_back({"stage drive", hasStage, hasStage ? rig_.stage()->describe() : "the rig has no stage drive"});
  if (hasStage) {
    const StageReadout r = rig_.read();
    checks.push_back({"drive ready", !r.fault(), r.fault() ? "the drive reports a fault" : "no fault"});
    const double budget = options_.repeats * 2 * 20.0;  // µm: a few counts per ramp, generously
    const bool travelOk = budget < std::min(rig_.travel().xUm, rig_.travel().yUm);
    checks.push_back(
        {"travel free", travelOk,
         "ramps move a few µm each; travel budget ±" + fmt(std::min(rig_.travel().xUm, rig_.travel().yUm), 0) + " µm"});
  }
  bool axesOk = !options_.axes.empty();
  for (int a : options_.axes) axesOk = axesOk && (a == 0 || a == 1);
  checks.push_back({"axes", axesOk, axesOk ? "X/Y leadscrew axes" : "axes must be 0 (X) and/or 1 (Y)"});
  if (options_.detection == MotionDetection::Vision) {
    PreflightCheck visible{"target visible", false, ""};
    if (!rig_.camera() || !rig_.targetSink()) {
      visible.message = "vision detection needs a camera and a target display";
    } else if (auto shown = rig_.showTarget(rig_.centrePlacement()); !shown) {
      visible.message = shown.error().message;
    } else {
      auto p = visionPosition(0);
      visible.ok = p.ok();
      visible.message = p ? "cross-hairs found" : p.error().message;
    }
    checks.push_back(visible);
  }
  return checks;
}

Status FrictionCalibration::start() {
  if (options_.repeats < 1 || !(options_.rampVPerS > 0) || !(options_.maxV > 0))
    return Status::fail(CalibErrc::BadOptions, "friction: repeats ≥ 1, ramp rate > 0 and max voltage > 0 required");
  plan_.clear();
  for (int a : options_.axes)
    for (int k = 0; k < options_.repeats; ++k) {
      plan_.push_back({a, +1});
      plan_.push_back({a, -1});
    }
  for (auto& t : thresholds_) t.clear();
  rampIndex_ = 0;
  resting_ = true;  // start with a rest: the stage is at standstill before the first ramp
  restTicks_ = 0;
  volts_ = 0;
  rampTicks_ = 0;
  origin_ = rig_.read().encoder;
  started_ = true;
  done_ = false;
  rig_.stop();
  return Ok{};
}

Result<double> FrictionCalibration::visionPosition(int axis) {
  auto f = rig_.capture();
  if (!f) return f.error();
  auto e = estimator_.estimate(f->gray);
  if (!e) return e.error();
  return axis == 0 ? e->xUm : e->yUm;
}

Result<bool> FrictionCalibration::step() {
  using R = Result<bool>;
  if (!started_) return R::fail(CalibErrc::NotStarted, "start() first");
  if (done_) return true;
  const double dt = rig_.controlPeriodS();
  const Ramp& ramp = plan_[rampIndex_];
  const StageReadout now = rig_.read();
  if (now.fault()) {
    rig_.stop();
    return R::fail(CalibErrc::DriveFault, "the drive reported a fault during " + label(ramp.axis, ramp.direction));
  }
  const double tx = std::abs(now.encoder[0] - origin_[0]), ty = std::abs(now.encoder[1] - origin_[1]);
  if (tx > rig_.travel().xUm || ty > rig_.travel().yUm) {
    rig_.stop();
    return R::fail(CalibErrc::TravelExceeded,
                   "the stage left its travel budget during " + label(ramp.axis, ramp.direction));
  }
  if (resting_) {
    auto s = rig_.drive({0, 0, 0});
    if (!s) return s.error();
    rig_.tick();
    if (++restTicks_ * dt >= options_.restS) {
      resting_ = false;
      volts_ = 0;
      rampTicks_ = 0;
      startEncoder_ = rig_.read().encoder[ramp.axis];
      rampTrace_.clear();
      rampMotion_.clear();
      if (options_.detection == MotionDetection::Vision) {
        auto p = visionPosition(ramp.axis);
        if (!p)
          return R::fail(CalibErrc::VisionLost,
                         "no estimate before ramp " + label(ramp.axis, ramp.direction) + ": " + p.error().message);
        startVision_ = *p;
      }
    }
    return false;
  }
  volts_ += options_.rampVPerS * dt;
  if (volts_ > options_.maxV) {
    rig_.stop();
    return R::fail(CalibErrc::NoMotion, "no motion on " + label(ramp.axis, ramp.direction) + " up to " +
                                            fmt(options_.maxV, 2) + " V (axis blocked, drive off or detection broken)");
  }
  std::array<double, 3> v{0, 0, 0};
  v[ramp.axis] = ramp.direction * volts_;
  if (auto s = rig_.drive(v); !s) return s.error();
  rig_.tick();
  ++rampTicks_;
  bool moved = false;
  double motion = 0;
  if (options_.detection == MotionDetection::Encoder) {
    const double enc = rig_.read().encoder[ramp.axis] - startEncoder_;
    // One encoder count in axis units (µm per count for a leadscrew axis).
    const double countUm = encoderCountUm(rig_.setup());
    motion = enc;
    moved = std::abs(enc) >= options_.detectCounts * countUm * 0.999;
  } else {
    const long long every = std::max<long long>(1, std::llround(options_.visionPeriodS / dt));
    if (rampTicks_ % every == 0) {
      auto p = visionPosition(ramp.axis);
      if (!p) {
        rig_.stop();
        return R::fail(CalibErrc::VisionLost,
                       "no estimate during ramp " + label(ramp.axis, ramp.direction) + ": " + p.error().message);
      }
      motion = *p - startVision_;
      moved = std::abs(motion) >= options_.visionThresholdUm;
    }
  }
  if (rampTicks_ % 10 == 0 || moved) {
    rampTrace_.push_back(volts_);
    rampMotion_.push_back(motion);
  }
  if (moved) {
    rig_.stop();
    thresholds_[slot(ramp.axis, ramp.direction)].push_back(volts_);
    ++rampIndex_;
    if (rampIndex_ >= plan_.size()) {
      done_ = true;
      return true;
    }
    resting_ = true;
    restTicks_ = 0;
  }
  return false;
}

double FrictionCalibration::progress() const {
  if (plan_.empty()) return 0;
  if (done_) return 1;
  const double inRamp = resting_ ? 0.0 : std::min(0.9, volts_ / 2.5);
  return (static_cast<double>(rampIndex_) + inRamp) / static_cast<double>(plan_.size());
}

std::string FrictionCalibration::phase() const {
  if (done_) return "done";
  if (!started_ || plan_.empty()) return "to do";
  const Ramp& r = plan_[rampIndex_];
  const int repeat = static_cast<int>(rampIndex_ % (2 * options_.repeats)) / 2 + 1;
  return std::string(resting_ ? "rest before " : "ramp ") + label(r.axis, r.direction) + " " + std::to_string(repeat) +
         "/" + std::to_string(options_.repeats) + (resting_ ? "" : " at " + fmt(volts_, 3) + " V");
}

void FrictionCalibration::abort() {
  rig_.stop();
  started_ = false;
  resting_ = true;
  volts_ = 0;
}

Result<CalibrationReport> FrictionCalibration::report() const {
  if (!done_)
    return Result<CalibrationReport>::fail(CalibErrc::NotFinished, "the friction calibration has not finished");
  return makeReport();
}

CalibrationReport FrictionCalibration::makeReport() const {
  CalibrationReport r;
  r.kind = kind();
  nlohmann::json thr = nlohmann::json::object(), sig = nlohmann::json::object(), hyst = nlohmann::json::object();
  std::vector<double> all;
  CalibrationPlot plot{"Breakaway voltage per ramp", "repeat", "|V| at motion onset (V)", {}, false};
  for (int a : {0, 1}) {
    bool measured = false;
    MeanSigma ms[2];
    for (int d : {+1, -1}) {
      const auto& t = thresholds_[slot(a, d)];
      if (t.empty()) continue;
      measured = true;
      ms[d > 0 ? 0 : 1] = meanSigma(t);
      const MeanSigma& m = ms[d > 0 ? 0 : 1];
      thr[label(a, d)] = m.mean;
      sig[label(a, d)] = m.sigma;
      all.insert(all.end(), t.begin(), t.end());
      PlotSeries s{label(a, d), {}, t, true};
      for (std::size_t i = 0; i < t.size(); ++i) s.x.push_back(static_cast<double>(i + 1));
      plot.series.push_back(s);
      r.summary.push_back(label(a, d) + ": " + fmt(m.mean, 4) + " ± " + fmt(m.sigma, 4) + " V (" + std::to_string(m.n) +
                          " ramps)");
    }
    if (measured && ms[0].n > 0 && ms[1].n > 0) {
      hyst[a == 0 ? "x" : "y"] = ms[0].mean - ms[1].mean;
      r.summary.push_back(std::string(a == 0 ? "X" : "Y") +
                          " hysteresis (+ minus −): " + fmt(ms[0].mean - ms[1].mean, 4) + " V");
    }
  }
  const MeanSigma overall = meanSigma(all);
  r.result = {{"threshold_v", thr},
              {"sigma_v", sig},
              {"hysteresis_v", hyst},
              {"proposed_threshold_v", overall.mean},
              {"proposed_sigma_v", overall.sigma},
              {"ramps", overall.n},
              {"ramp_v_per_s", options_.rampVPerS},
              {"detection", options_.detection == MotionDetection::Encoder ? "encoder" : "vision"}};
  r.summary.push_back("proposed threshold " + fmt(overall.mean, 4) + " V (mean of all ramps; dissertation: 1.25 V)");
  r.plots.push_back(plot);
  if (!rampTrace_.empty()) {
    CalibrationPlot last{"Last ramp", "drive (V)", "displacement (µm)", {}, false};
    last.series.push_back({"motion", rampTrace_, rampMotion_, false});
    r.plots.push_back(last);
  }
  // Profile: the predictor's friction-threshold model (SmithPredictor frictionThresholdV) and the
  // per-direction measurements.
  r.profileValues["controller.friction_threshold_v"] = overall.mean;
  for (const auto& [k, v] : thr.items()) {
    const std::string axis = k.substr(0, 1);
    r.profileValues["stage." + axis + ".breakaway_" + (k[1] == '+' ? "pos" : "neg") + "_v"] = v;
  }
  r.figures = r.result;
  return r;
}

}  // namespace mtp
