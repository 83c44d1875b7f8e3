#include "mtp/calib/SysidCalibration.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "mtp/analysis/Margins.h"
#include "mtp/analysis/TransferFunction.h"
#include "mtp/calib/CalibErrc.h"

namespace mtp {
namespace {
constexpr int kTicksPerStep = 10;
std::string fmt(double v, int prec) {
  std::ostringstream os;
  os.setf(std::ios::fixed);
  os.precision(prec);
  os << v;
  return os.str();
}
std::string sci(double v) {
  std::ostringstream os;
  os.precision(6);
  os << v;
  return os.str();
}
// Held-out record: the chirp's segments in reverse order, half as long, at −80 % amplitude (the
// sign reversal drives the stage back towards where the chirp started).
std::vector<double> validationSignal(const ChirpParams& chirp, double dt) {
  ChirpParams v = chirp;
  v.amplitudeV = -0.8 * chirp.amplitudeV;
  std::reverse(v.segments.begin(), v.segments.end());
  for (auto& s : v.segments) s.durationS *= 0.5;
  return chirpSignal(v, dt);
}
const char* axisName(int a) { return a == 0 ? "x" : "y"; }
}  // namespace

ArxParams profileArx(const Setup& setup, int axis) {
  return axis == 0 || axis == 1 ? setup.stage.arx[axis].value_or(ArxParams{}) : ArxParams{};
}

double SysidCalibration::predictedExcursionUm(const ArxParams& model, const std::vector<double>& u,
                                              double outputPerRad) {
  const std::vector<double> y = simulateArx(model, u);
  double m = 0;
  for (double v : y) m = std::max(m, std::abs(v));
  return m * outputPerRad;
}

SysidCalibration::SysidCalibration(CalibrationRig& rig, SysidOptions options)
    : rig_(rig), options_(std::move(options)) {}

double SysidCalibration::angleRad() const { return rig_.read().encoder[options_.axis] / kLcamUmPerRad; }

std::vector<PreflightCheck> SysidCalibration::preflight() {
  std::vector<PreflightCheck> checks;
  checks.push_back({"e-stop reset", !rig_.eStopEngaged(),
                    rig_.eStopEngaged() ? "the emergency stop is latched; reset it first" : "not engaged"});
  const bool hasStage = rig_.stage() != nullptr;
  checks.push_back({"stage drive", hasStage, hasStage ? rig_.stage()->describe() : "the rig has no stage drive"});
  const bool axisOk = options_.axis == 0 || options_.axis == 1;
  checks.push_back(
      {"axis", axisOk, axisOk ? std::string("identifying ") + axisName(options_.axis) : "axis must be 0 or 1"});
  if (!hasStage || !axisOk) return checks;
  checks.push_back(
      {"drive ready", !rig_.read().fault(), rig_.read().fault() ? "the drive reports a fault" : "no fault"});
  // Amplitude within the drive saturation and the travel (predicted with the current model).
  const double dt = rig_.controlPeriodS();
  ChirpParams c = options_.chirp;
  c.amplitudeV = std::min(c.amplitudeV, kDriveSaturationV);
  ArxParams model = profileArx(rig_.setup(), options_.axis);
  if (std::abs(model.dtS - dt) > 1e-12) model = arxFromMotor(motorFromArx(model), dt);
  const double travel = options_.axis == 0 ? rig_.travel().xUm : rig_.travel().yUm;
  const double budget = options_.travelFraction * travel;
  // Both records back to back (the validation record starts where the chirp left the stage).
  std::vector<double> both = chirpSignal(c, dt);
  const std::vector<double> valid = validationSignal(c, dt);
  both.insert(both.end(), valid.begin(), valid.end());
  double excursion = predictedExcursionUm(model, both, kLcamUmPerRad);
  if (excursion > budget && excursion > 0) {
    c.amplitudeV *= budget / excursion;
    excursion = budget;
  }
  amplitudeV_ = c.amplitudeV;
  predictedUm_ = excursion;
  const bool ampOk = amplitudeV_ >= options_.minAmplitudeV;
  checks.push_back({"travel free", ampOk,
                    "chirp " + fmt(amplitudeV_, 2) + " V, predicted excursion " + fmt(excursion, 0) + " µm of ±" +
                        fmt(travel, 0) + " µm" + (ampOk ? "" : ": amplitude too small to identify, free more travel")});
  return checks;
}

Status SysidCalibration::start() {
  if (amplitudeV_ <= 0) {
    const auto checks = preflight();
    for (const auto& c : checks)
      if (!c.ok) return Status::fail(CalibErrc::PreflightFailed, c.name + ": " + c.message);
  }
  const double dt = rig_.controlPeriodS();
  ChirpParams c = options_.chirp;
  c.amplitudeV = amplitudeV_;
  chirpU_ = chirpSignal(c, dt);
  validU_ = validationSignal(c, dt);
  origin_ = rig_.read().encoder[options_.axis];
  u_.assign(2, 0.0);
  y_.assign(2, angleRad());
  uv_.clear();
  yv_.clear();
  index_ = 0;
  stage_ = 0;
  restTicks_ = 0;
  maxExcursionUm_ = 0;
  started_ = true;
  return Ok{};
}

Result<bool> SysidCalibration::step() {
  using R = Result<bool>;
  if (!started_) return R::fail(CalibErrc::NotStarted, "start() first");
  if (stage_ == 3) return true;
  const double travel = options_.axis == 0 ? rig_.travel().xUm : rig_.travel().yUm;
  for (int k = 0; k < kTicksPerStep; ++k) {
    if (stage_ == 1) {
      if (auto s = rig_.drive({0, 0, 0}); !s) return s.error();
      rig_.tick();
      if (++restTicks_ * rig_.controlPeriodS() >= options_.restS) {
        stage_ = 2;
        index_ = 0;
        uv_.assign(2, 0.0);
        yv_.assign(2, angleRad());
      }
      continue;
    }
    const std::vector<double>& src = stage_ == 0 ? chirpU_ : validU_;
    if (index_ >= src.size()) {
      rig_.stop();
      stage_ = stage_ == 0 ? 1 : 3;
      if (stage_ == 3) return true;
      continue;
    }
    std::array<double, 3> v{0, 0, 0};
    v[options_.axis] = src[index_++];
    if (auto s = rig_.drive(v); !s) return s.error();
    rig_.tick();
    const StageReadout r = rig_.read();
    if (r.fault()) {
      rig_.stop();
      return R::fail(CalibErrc::DriveFault, "the drive reported a fault during the chirp");
    }
    const double excursion = std::abs(r.encoder[options_.axis] - origin_);
    maxExcursionUm_ = std::max(maxExcursionUm_, excursion);
    if (excursion > travel) {
      rig_.stop();
      return R::fail(CalibErrc::TravelExceeded,
                     "the chirp left the travel budget (±" + fmt(travel, 0) + " µm); stage stopped");
    }
    (stage_ == 0 ? u_ : uv_).push_back(v[options_.axis]);
    (stage_ == 0 ? y_ : yv_).push_back(r.encoder[options_.axis] / kLcamUmPerRad);
  }
  return false;
}

double SysidCalibration::progress() const {
  const double total = static_cast<double>(chirpU_.size() + validU_.size());
  if (stage_ == 3) return 1;
  if (total <= 0) return 0;
  const double doneN =
      stage_ == 0 ? static_cast<double>(index_) : static_cast<double>(chirpU_.size() + (stage_ == 2 ? index_ : 0));
  return doneN / total;
}

std::string SysidCalibration::phase() const {
  if (!started_) return "to do";
  const double dt = rig_.controlPeriodS();
  switch (stage_) {
    case 0:
      return "chirp " + fmt(index_ * dt, 1) + " / " + fmt(chirpU_.size() * dt, 1) + " s";
    case 1:
      return "rest";
    case 2:
      return "validation record " + fmt(index_ * dt, 1) + " / " + fmt(validU_.size() * dt, 1) + " s";
    default:
      return "done";
  }
}

void SysidCalibration::abort() {
  rig_.stop();
  started_ = false;
}

Result<CalibrationReport> SysidCalibration::report() const {
  if (stage_ != 3)
    return Result<CalibrationReport>::fail(CalibErrc::NotFinished, "the identification has not finished");
  return makeReport();
}

Result<CalibrationReport> SysidCalibration::makeReport() const {
  const double dt = rig_.controlPeriodS();
  auto est = estimateArx21(u_, y_, dt, options_.estimator);
  if (!est) return est.error();
  const ArxParams& a = *est;
  const std::span<const double> uc(u_), yc(y_), uvs(uv_), yvs(yv_);
  const std::vector<double> simEst = simulateArx(a, uc.subspan(2), yc[1], yc[0]);
  const double fitEst = fitPercent(yc.subspan(2), simEst);
  const std::vector<double> simVal = simulateArx(a, uvs.subspan(2), yvs[1], yvs[0]);
  const double fitVal = fitPercent(yvs.subspan(2), simVal);
  const ArxParams prior = profileArx(rig_.setup(), options_.axis);

  CalibrationReport r;
  r.kind = kind();
  r.result = {{"axis", axisName(options_.axis)},
              {"a1", a.a1},
              {"a2", a.a2},
              {"b0", a.b0},
              {"dt_s", a.dtS},
              {"fit_percent", fitVal},
              {"estimation_fit_percent", fitEst},
              {"amplitude_v", amplitudeV_},
              {"predicted_excursion_um", predictedUm_},
              {"max_excursion_um", maxExcursionUm_},
              {"samples", static_cast<int>(u_.size())}};
  r.summary.push_back("ARX(2,1): [1 " + sci(a.a1) + " z⁻¹ + " + sci(a.a2) + " z⁻²] θ = " + sci(a.b0) + " V");
  r.summary.push_back("fit " + fmt(fitVal, 2) + " % on the held-out record (" + fmt(fitEst, 2) + " % on the chirp)");
  r.summary.push_back("profile had a1 = " + sci(prior.a1) + ", a2 = " + sci(prior.a2) + ", b0 = " + sci(prior.b0));
  r.summary.push_back("chirp " + fmt(amplitudeV_, 2) + " V; largest excursion " + fmt(maxExcursionUm_, 0) + " µm");

  // Model vs measured (held-out record, decimated for plotting).
  CalibrationPlot fit{"Held-out record: measured vs ARX model", "t (s)", "θ (rad)", {}, false};
  PlotSeries meas{"measured (encoder)", {}, {}, false}, mod{"ARX model (free run)", {}, {}, false};
  for (std::size_t n = 0; n < simVal.size(); n += 10) {
    meas.x.push_back(n * dt);
    meas.y.push_back(yvs[n + 2]);
    mod.x.push_back(n * dt);
    mod.y.push_back(simVal[n]);
  }
  fit.series = {meas, mod};
  r.plots.push_back(fit);

  // Bode of the loop: plant (µm/V) × kp × vision delay, exact delay (analysis/Margins).
  double kp = options_.loopKp;
  if (kp <= 0) {
    const int a = options_.axis == 1 ? 1 : 0;
    kp = rig_.setup().controller.axis[a].kp.value_or(0.08);
  }
  const double delay = options_.loopDelayS >= 0 ? options_.loopDelayS : 0.0167;
  TransferFunction loop = plantTransferFunction(motorFromArx(a));
  loop.gain *= kp;
  loop.delayS = delay;
  CalibrationPlot mag{"Bode: plant × Kp × delay", "ω (rad/s)", "|L| (dB)", {}, true};
  CalibrationPlot ph{"Bode phase", "ω (rad/s)", "∠L (deg)", {}, true};
  PlotSeries ms{"|L(jω)|", {}, {}, false}, ps{"∠L(jω)", {}, {}, false};
  for (int i = 0; i <= 200; ++i) {
    const double w = std::pow(10.0, -1.0 + 4.0 * i / 200.0);
    ms.x.push_back(w);
    ms.y.push_back(magnitudeDb(loop, w));
    ps.x.push_back(w);
    ps.y.push_back(continuousPhaseRad(loop, w) * 180.0 / 3.14159265358979323846);
  }
  mag.series.push_back(ms);
  ph.series.push_back(ps);
  r.plots.push_back(mag);
  r.plots.push_back(ph);
  nlohmann::json margins = {{"kp_v_per_um", kp}, {"delay_s", delay}};
  if (auto m = computeMargins(loop); m) {
    const auto opt = [](const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); };
    margins["gain_crossover_rad_s"] = opt(m->gainCrossoverRadS);
    margins["phase_margin_deg"] = opt(m->phaseMarginDeg);
    margins["phase_crossover_rad_s"] = opt(m->phaseCrossoverRadS);
    margins["gain_margin_db"] = opt(m->gainMarginDb);
    r.summary.push_back("margins with Kp = " + fmt(kp, 3) + " V/µm, delay " + fmt(delay * 1000, 1) + " ms: GM " +
                        (m->gainMarginDb ? fmt(*m->gainMarginDb, 2) + " dB" : std::string("∞")) + ", PM " +
                        (m->phaseMarginDeg ? fmt(*m->phaseMarginDeg, 1) + "°" : std::string("—")));
  }
  r.result["margins"] = margins;
  const std::string key = std::string("stage.") + axisName(options_.axis) + ".arx";
  r.profileValues[key] = {{"a1", a.a1}, {"a2", a.a2}, {"b0", a.b0}, {"dt_s", a.dtS}};
  r.figures = r.result;
  r.figures["previous"] = {{"a1", prior.a1}, {"a2", prior.a2}, {"b0", prior.b0}};
  return r;
}

}  // namespace mtp
