// `mtp stats [--setup S] [--method crosshair|checker|grid] [--series x|y --per-step N [--step-um D]] IMAGE...`
// The statistics of chapter 4 over a set of frames, one JSON object on stdout:
//  - static sample (default): mean, σ and the 6σ resolution of x, y (LCD µm) and θ (rad)
//    (Table 4.5) and the normal-probability-plot correlation of each (Fig 4.15);
//  - displacement series (--series): frames in input order, N per step; the step means' distance
//    from step 0 against k·step (µm): regression slope, r and maximum deviation (Tables 4.2-4.4).
// Positions are converted to LCD µm with the sample's mean M⁻¹ (from the dots when measured) and
// mean θ, as the dissertation does ("averaged from all samples").
// --out RUN.mtprun records the test as a run file (kind "resolution", or "displacement" with
// --series) that `mtp report` renders as Table 4.5 / Fig 4.15-4.17, or Tables 4.2/4.3 / Fig 4.13:
// one frame record per input image (t_s = its input index, images carry no exposure time; the
// LCD µm position in the sample's mean frame as above; failed images with their error code), for a
// series one target record per step (the known displacement along the axis, from its first frame
// on), the profile and its calibration ids, the options and the printed result (parameters and a
// "stats_result" event). Recording is opt-in, as for `mtp simulate --out`: the images already are
// the measurement, and re-running the statistics over them should not pile up run files.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>

#include "CliSupport.h"
#include "CommandRegistry.h"
#include "mtp/GitHash.h"
#include "mtp/analysis/Statistics.h"
#include "mtp/geometry/Pose2.h"
#include "mtp/io/ProfileCalibration.h"
#include "mtp/io/RunFileWriter.h"
#include "mtp/vision/FrameInput.h"
#include "mtp/vision/PoseEstimator.h"

namespace mtp::cli {
namespace {

struct StatsArgs {
  std::string setup, method, series;
  int perStep = 0;
  double stepUm = 0;
  std::string out;
  bool overwrite = false;
  std::vector<std::string> images;
};

/// One input image: its estimate (when ok) or why it failed.
struct Frame {
  bool ok = false;
  PoseEstimate e;
  std::string error;
};

/// True when `image` is a rendered (synthetic) frame: the ground truth NAME.json that `mtp render`
/// and the estimation data set's renderer write beside NAME.png (an object with "x_px" and the
/// renderer's "params"). A missing or unreadable side file means "not known to be rendered".
bool renderedFrame(const std::string& image) {
  std::filesystem::path truth(image);
  truth.replace_extension(".json");
  std::error_code ec;
  if (truth == std::filesystem::path(image) || !std::filesystem::is_regular_file(truth, ec)) return false;
  std::ifstream in(truth);
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  return j.is_object() && j.contains("x_px") && j["x_px"].is_number() && j.contains("params") &&
         j["params"].is_object();
}

/// Writes the run file of one `mtp stats` call (see the file comment). `lcdUm` maps an estimate to
/// LCD µm in the sample's mean frame, `thetaRad` to θ unwrapped about the sample mean (as the
/// statistics use them); `result` is the JSON printed on stdout.
Status recordStatsRun(const StatsArgs& a, const Setup& s, const std::vector<Frame>& frames,
                      const std::function<Eigen::Vector2d(const PoseEstimate&)>& lcdUm,
                      const std::function<double(const PoseEstimate&)>& thetaRad, const nlohmann::json& result,
                      double stepUm, double direction) {
  const bool series = !a.series.empty();
  RunProvenance p;
  p.program_version = MTP_VERSION;
  p.git_hash = MTP_GIT_HASH;
  p.kind = series ? "displacement" : "resolution";
  p.protocol = "offline frames";
  p.path_name = series
                    ? "displacement-" + a.series + "-" + std::to_string((frames.size() + a.perStep - 1) / a.perStep) +
                          "x" + std::to_string(a.perStep)
                    : "resolution-" + std::to_string(frames.size());
  p.profile = toJson(s);
  p.calibration_ids = activeCalibrationIds(s.calibrations);
  // Simulation when every frame was rendered (its ground truth beside it); else frames of unknown
  // origin (a camera's, or files without their truth) are not claimed to be simulated.
  std::size_t rendered = 0;
  for (const std::string& img : a.images) rendered += renderedFrame(img) ? 1 : 0;
  p.simulated = !a.images.empty() && rendered == a.images.size();
  nlohmann::json par{{"source", "mtp stats"},
                     {"setup", a.setup.empty() ? std::string("(built-in default)") : a.setup},
                     {"method", a.method.empty() ? std::string("(setup pattern)") : a.method},
                     {"images", a.images},
                     {"time_base", "t_s = input index of the image (files carry no exposure time)"},
                     {"frames_rendered", rendered},
                     {"frame_source", p.simulated    ? "rendered frames (ground truth NAME.json beside each)"
                                      : rendered > 0 ? "mixed: some frames rendered, some of unknown origin"
                                                     : "image files of unknown origin (no ground truth beside them)"}};
  for (const char* k : {"inv_magnification", "inv_magnification_from_dots", "lcd_um_per_px", "ok", "n"})
    if (result.contains(k)) par[k] = result[k];
  if (series) {
    par["axis"] = a.series;
    par["per_step"] = a.perStep;
    par["step_um"] = stepUm;
    par["direction"] = direction;
    par["pitch_um"] = a.series == "x" ? s.lcd.pitchHUm : s.lcd.pitchVUm;  // LCD pixel pitch of the axis
  }
  p.parameters = par;
  RunFileWriterOptions o;
  o.overwrite = a.overwrite;
  auto w = RunFileWriter::open(a.out, p, o);
  if (!w) return w.error();
  std::vector<FrameRecord> records;
  records.reserve(frames.size());
  for (std::size_t i = 0; i < frames.size(); ++i) {
    FrameRecord r;
    r.t_s = static_cast<double>(i);
    r.ok = frames[i].ok;
    if (r.ok) {
      const PoseEstimate& e = frames[i].e;
      const Eigen::Vector2d um = lcdUm(e);
      r.x_px = e.xPx;
      r.y_px = e.yPx;
      r.theta_rad = thetaRad(e);
      r.x_um = um.x();
      r.y_um = um.y();
      r.quality = e.quality.converged ? 1.0 : 0.5;
      r.residual_px = e.quality.residualRmsPx;
      r.iterations = e.quality.newtonIterations;
      if (e.covPx.diagonal().minCoeff() > 0) {
        r.sigma_x_um = e.sigmaXUm;
        r.sigma_y_um = e.sigmaYUm;
        r.sigma_theta_rad = e.sigmaThetaRad;
        r.cov_px = {e.covPx(0, 0), e.covPx(0, 1), e.covPx(0, 2), e.covPx(1, 1), e.covPx(1, 2), e.covPx(2, 2)};
      }
    } else {
      r.error = frames[i].error;
    }
    records.push_back(std::move(r));
  }
  (*w)->appendFrames(records);
  if (series) {
    for (std::size_t k = 0; k * a.perStep < frames.size(); ++k) {
      TargetRecord t;
      t.t_s = static_cast<double>(k * a.perStep);
      (a.series == "x" ? t.x_um : t.y_um) = direction * static_cast<double>(k) * stepUm;
      t.offset_code = -1;
      (*w)->appendTarget(t);
    }
  }
  (*w)->appendEvent(static_cast<double>(frames.size()), "stats_result", result.dump());
  const bool ok = !result.contains("error");
  return (*w)->finish(ok ? RunStatus::Success : RunStatus::Failed, ok ? "" : result["error"].get<std::string>());
}

/// RMS over the valid frames of the estimator's reported σ of axis 0 (x, LCD µm), 1 (y) or 2 (θ, rad).
double rmsSigma(const std::vector<Frame>& frames, int axis) {
  double s2 = 0;
  int n = 0;
  for (const Frame& f : frames) {
    if (!f.ok) continue;
    const double s = axis == 0 ? f.e.sigmaXUm : axis == 1 ? f.e.sigmaYUm : f.e.sigmaThetaRad;
    s2 += s * s;
    ++n;
  }
  return n > 0 ? std::sqrt(s2 / n) : 0.0;
}

nlohmann::json describeJson(const std::vector<double>& v) {
  auto s = describeSample(v);
  if (!s.ok()) return {{"error", s.error().name()}};
  nlohmann::json j{{"mean", s->mean}, {"std", s->stddev}, {"r6", s->resolution}, {"min", s->min}, {"max", s->max}};
  auto p = normalProbabilityPlot(v);
  j["normal_plot_r"] = p.ok() ? nlohmann::json(p->correlation) : nlohmann::json(nullptr);
  return j;
}

Runner setup(CLI::App& sub) {
  auto a = std::make_shared<StatsArgs>();
  sub.add_option("--setup", a->setup, "setup or profile JSON (default: built-in default setup)");
  sub.add_option("--method", a->method, "crosshair, checker or grid (default: the setup's pattern)")
      ->check(CLI::IsMember({"crosshair", "checker", "grid"}));
  sub.add_option("--series", a->series, "displacement series along LCD x or y")->check(CLI::IsMember({"x", "y"}));
  sub.add_option("--per-step", a->perStep, "frames per step of the series (input order)")->check(CLI::PositiveNumber);
  sub.add_option("--step-um", a->stepUm, "known step, LCD µm (default: one stripe H/3 for x, one row V for y)")
      ->check(positiveNumber("µm"));
  sub.add_option("--out", a->out, "also record the test into this run file (.mtprun) for `mtp report`");
  sub.add_flag("--overwrite", a->overwrite, "replace an existing --out file");
  sub.add_option("IMAGE", a->images, "image files")->required();
  return [a] {
    if (!a->out.empty()) {
      std::vector<std::pair<std::string, std::string>> inputs{{"--setup", a->setup}};
      for (const std::string& img : a->images) inputs.emplace_back("image", img);
      checkOutputFile("--out", a->out, a->overwrite, inputs);
    }
    if (!a->series.empty() && a->perStep <= 0) throw UsageError("--series needs --per-step N");
    if (!a->series.empty() && static_cast<int>(a->images.size()) < 2 * a->perStep)
      throw UsageError("--series needs at least two steps of --per-step frames");
    const Setup s = setupOrDefault(a->setup);
    EstimatorConfig cfg{s.camera, s.lcd, s.target, {}};
    const TargetPattern pattern = a->method.empty() ? s.target.pattern : *targetPatternFromName(a->method);
    cfg.options.method = pattern == TargetPattern::Checker ? EstimatorMethod::Checker
                         : pattern == TargetPattern::Grid  ? EstimatorMethod::Grid
                                                           : EstimatorMethod::Crosshair;
    if (pattern == TargetPattern::Grid) cfg.layout.pattern = TargetPattern::Grid;
    PoseEstimator estimator(cfg);
    std::vector<Frame> frames;
    nlohmann::json failed = nlohmann::json::array();
    double magSum = 0, thetaS = 0, thetaC = 0;
    int magN = 0, okN = 0;
    for (const std::string& file : a->images) {
      Frame f;
      auto img = readGray8(file);
      if (img.ok()) {
        auto r = estimator.estimate(*img);
        if (r.ok()) {
          f.ok = true;
          f.e = *r;
          ++okN;
          if (r->dotsMeasured) {
            magSum += r->invMagnification;
            ++magN;
          }
          // θ mean on the circle of period π/2 unless absolute (then 2π).
          const double per = r->thetaAbsolute ? 1.0 : 4.0;
          thetaS += std::sin(per * r->thetaRad);
          thetaC += std::cos(per * r->thetaRad);
        } else {
          f.error = r.error().name();
          failed.push_back({{"file", file}, {"error", r.error().name()}, {"message", r.error().message}});
        }
      } else {
        f.error = img.error().name();
        failed.push_back({{"file", file}, {"error", img.error().name()}, {"message", img.error().message}});
      }
      frames.push_back(f);
    }
    nlohmann::json out{{"n", frames.size()}, {"ok", okN}, {"failed", failed}};
    Eigen::Matrix2d toLcd = Eigen::Matrix2d::Identity();
    auto lcdOf = [&](const PoseEstimate& e) {
      return Eigen::Vector2d(toLcd * (Eigen::Vector2d(e.xPx, e.yPx) - s.camera.principalPoint()));
    };
    double thetaMean = 0;
    bool absolute = true;
    auto thetaOf = [&](const PoseEstimate& e) {
      return thetaMean + wrapPeriod(e.thetaRad - thetaMean, absolute ? 2 * std::numbers::pi : std::numbers::pi / 2);
    };
    double step = 0, direction = 1;
    // Prints the result (last stdout line) after recording the run when --out is given.
    auto finish = [&](int rc) {
      if (!a->out.empty()) {
        const Status st = recordStatsRun(*a, s, frames, lcdOf, thetaOf, out, step, direction);
        if (!st.ok()) {
          out["run_file_error"] = st.error().message;
          printJsonLine(out);
          return 1;
        }
        out["run_file"] = a->out;
      }
      printJsonLine(out);
      return rc;
    };
    if (okN < 2) {
      out["error"] = "too_few_estimates";
      return finish(1);
    }
    absolute = std::all_of(frames.begin(), frames.end(), [](const Frame& f) { return !f.ok || f.e.thetaAbsolute; });
    thetaMean = std::atan2(thetaS, thetaC) / (absolute ? 1.0 : 4.0);
    const double invMag = magN > 0 ? magSum / magN : s.camera.invMagnification;
    const double um = s.camera.pixelUm * invMag;
    toLcd = rotation(-thetaMean) * um;
    out["inv_magnification"] = invMag;
    out["inv_magnification_from_dots"] = magN > 0;
    out["lcd_um_per_px"] = um;
    if (a->series.empty()) {
      std::vector<double> xs, ys, ts;
      for (const Frame& f : frames) {
        if (!f.ok) continue;
        const Eigen::Vector2d p = lcdOf(f.e);
        xs.push_back(p.x());
        ys.push_back(p.y());
        ts.push_back(thetaOf(f.e));
      }
      out["x_um"] = describeJson(xs);
      out["y_um"] = describeJson(ys);
      out["theta_rad"] = describeJson(ts);
      // The estimator's own per-frame σ (RMS over the frames), beside the sample's σ.
      out["x_um"]["reported_sigma"] = rmsSigma(frames, 0);
      out["y_um"]["reported_sigma"] = rmsSigma(frames, 1);
      out["theta_rad"]["reported_sigma"] = rmsSigma(frames, 2);
      return finish(0);
    }
    step = a->stepUm > 0 ? a->stepUm : (a->series == "x" ? s.lcd.stripePitchUm() : s.lcd.pitchVUm);
    std::vector<Eigen::Vector2d> means;
    for (std::size_t k = 0; k * a->perStep < frames.size(); ++k) {
      Eigen::Vector2d m = Eigen::Vector2d::Zero();
      int n = 0;
      for (std::size_t i = k * a->perStep; i < std::min(frames.size(), (k + 1) * a->perStep); ++i)
        if (frames[i].ok) {
          m += lcdOf(frames[i].e);
          ++n;
        }
      if (n == 0) {
        out["error"] = "step_without_estimate";
        out["step"] = k;
        return finish(1);
      }
      means.push_back(m / n);
    }
    // Direction of the stepping along the axis (the regression uses the distance, the run file the
    // signed known position).
    const double along = a->series == "x" ? (means.back() - means.front()).x() : (means.back() - means.front()).y();
    direction = along < 0 ? -1.0 : 1.0;
    std::vector<double> known, measured;
    nlohmann::json steps = nlohmann::json::array();
    for (std::size_t k = 0; k < means.size(); ++k) {
      known.push_back(k * step);
      measured.push_back((means[k] - means[0]).norm());
      const auto first = frames.begin() + static_cast<std::ptrdiff_t>(k * a->perStep);
      const std::vector<Frame> stepFrames(
          first, frames.begin() + static_cast<std::ptrdiff_t>(std::min(frames.size(), (k + 1) * a->perStep)));
      steps.push_back({{"known_um", known.back()},
                       {"measured_um", measured.back()},
                       {"reported_sigma_um", rmsSigma(stepFrames, a->series == "x" ? 0 : 1)}});
    }
    out["axis"] = a->series;
    out["step_um"] = step;
    out["steps"] = steps;
    auto r = linearRegression(known, measured);
    if (r.ok()) {
      out["slope"] = r->slope;
      out["intercept_um"] = r->intercept;
      out["r"] = r->r;
      out["slope_through_origin"] = r->slopeThroughOrigin;
      out["max_dev_um"] = r->maxDeviation;
    } else {
      out["error"] = r.error().name();
    }
    return finish(0);  // a degenerate regression is reported in "error" (and the run file marks it failed)
  };
}

const bool kRegistered = registerCommand(
    {"stats", "Chapter-4 statistics over frames: 6σ resolution, normal plot, displacement regression", &setup});

}  // namespace
}  // namespace mtp::cli
