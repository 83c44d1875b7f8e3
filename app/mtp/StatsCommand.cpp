// `mtp stats [--setup S] [--method crosshair|checker] [--series x|y --per-step N [--step-um D]] IMAGE...`
// The statistics of chapter 4 over a set of frames, one JSON object on stdout:
//  - static sample (default): mean, σ and the 6σ resolution of x, y (LCD µm) and θ (rad)
//    (Table 4.5) and the normal-probability-plot correlation of each (Fig 4.15);
//  - displacement series (--series): frames in input order, N per step; the step means' distance
//    from step 0 against k·step (µm): regression slope, r and maximum deviation (Tables 4.2-4.4).
// Positions are converted to LCD µm with the sample's mean M⁻¹ (from the dots when measured) and
// mean θ, as the dissertation does ("averaged from all samples").
#include <cmath>

#include "CliSupport.h"
#include "CommandRegistry.h"
#include "mtp/analysis/Statistics.h"
#include "mtp/geometry/Pose2.h"
#include "mtp/vision/FrameInput.h"
#include "mtp/vision/PoseEstimator.h"

namespace mtp::cli {
namespace {

struct StatsArgs {
  std::string setup, method, series;
  int perStep = 0;
  double stepUm = 0;
  std::vector<std::string> images;
};

nlohmann::json describeJson(const std::vector<double>& v) {
  auto s = describeSample(v);
  if (!s.ok()) return {{"error", s.error().code}};
  nlohmann::json j{{"mean", s->mean}, {"std", s->stddev}, {"r6", s->resolution}, {"min", s->min}, {"max", s->max}};
  auto p = normalProbabilityPlot(v);
  j["normal_plot_r"] = p.ok() ? nlohmann::json(p->correlation) : nlohmann::json(nullptr);
  return j;
}

Runner setup(CLI::App& sub) {
  auto a = std::make_shared<StatsArgs>();
  sub.add_option("--setup", a->setup, "setup or profile JSON (default: built-in default setup)");
  sub.add_option("--method", a->method, "crosshair or checker (default: the setup's pattern)")
      ->check(CLI::IsMember({"crosshair", "checker"}));
  sub.add_option("--series", a->series, "displacement series along LCD x or y")->check(CLI::IsMember({"x", "y"}));
  sub.add_option("--per-step", a->perStep, "frames per step of the series (input order)")->check(CLI::PositiveNumber);
  sub.add_option("--step-um", a->stepUm, "known step, LCD µm (default: one stripe H/3 for x, one row V for y)")
      ->check(CLI::PositiveNumber);
  sub.add_option("IMAGE", a->images, "image files")->required();
  return [a] {
    if (!a->series.empty() && a->perStep <= 0) throw UsageError("--series needs --per-step N");
    if (!a->series.empty() && static_cast<int>(a->images.size()) < 2 * a->perStep)
      throw UsageError("--series needs at least two steps of --per-step frames");
    const Setup s = setupOrDefault(a->setup);
    EstimatorConfig cfg{s.camera, s.lcd, s.target, {}};
    const bool checker = a->method.empty() ? s.target.pattern == TargetPattern::Checker : a->method == "checker";
    cfg.options.method = checker ? EstimatorMethod::Checker : EstimatorMethod::Crosshair;
    PoseEstimator estimator(cfg);
    struct Frame {
      bool ok = false;
      PoseEstimate e;
    };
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
          if (r->dotsMeasured) { magSum += r->invMagnification; ++magN; }
          // θ mean on the circle of period π/2 unless absolute (then 2π).
          const double per = r->thetaAbsolute ? 1.0 : 4.0;
          thetaS += std::sin(per * r->thetaRad);
          thetaC += std::cos(per * r->thetaRad);
        } else {
          failed.push_back({{"file", file}, {"error", r.error().code}, {"message", r.error().message}});
        }
      } else {
        failed.push_back({{"file", file}, {"error", img.error().code}, {"message", img.error().message}});
      }
      frames.push_back(f);
    }
    nlohmann::json out{{"n", frames.size()}, {"ok", okN}, {"failed", failed}};
    if (okN < 2) {
      out["error"] = "too_few_estimates";
      printJsonLine(out);
      return 1;
    }
    const bool absolute = std::all_of(frames.begin(), frames.end(), [](const Frame& f) { return !f.ok || f.e.thetaAbsolute; });
    const double thetaMean = std::atan2(thetaS, thetaC) / (absolute ? 1.0 : 4.0);
    const double invMag = magN > 0 ? magSum / magN : s.camera.invMagnification;
    const double um = s.camera.pixelUm * invMag;
    const Eigen::Matrix2d toLcd = rotation(-thetaMean) * um;
    auto lcdOf = [&](const PoseEstimate& e) {
      return Eigen::Vector2d(toLcd * (Eigen::Vector2d(e.xPx, e.yPx) - s.camera.principalPoint()));
    };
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
        ts.push_back(thetaMean + wrapPeriod(f.e.thetaRad - thetaMean, absolute ? 2 * std::numbers::pi : std::numbers::pi / 2));
      }
      out["x_um"] = describeJson(xs);
      out["y_um"] = describeJson(ys);
      out["theta_rad"] = describeJson(ts);
      printJsonLine(out);
      return 0;
    }
    const double step = a->stepUm > 0 ? a->stepUm : (a->series == "x" ? s.lcd.stripePitchUm() : s.lcd.pitchVUm);
    std::vector<Eigen::Vector2d> means;
    for (std::size_t k = 0; k * a->perStep < frames.size(); ++k) {
      Eigen::Vector2d m = Eigen::Vector2d::Zero();
      int n = 0;
      for (std::size_t i = k * a->perStep; i < std::min(frames.size(), (k + 1) * a->perStep); ++i)
        if (frames[i].ok) { m += lcdOf(frames[i].e); ++n; }
      if (n == 0) {
        out["error"] = "step_without_estimate";
        out["step"] = k;
        printJsonLine(out);
        return 1;
      }
      means.push_back(m / n);
    }
    std::vector<double> known, measured;
    nlohmann::json steps = nlohmann::json::array();
    for (std::size_t k = 0; k < means.size(); ++k) {
      known.push_back(k * step);
      measured.push_back((means[k] - means[0]).norm());
      steps.push_back({{"known_um", known.back()}, {"measured_um", measured.back()}});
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
      out["error"] = r.error().code;
    }
    printJsonLine(out);
    return 0;
  };
}

const bool kRegistered =
    registerCommand({"stats", "Chapter-4 statistics over frames: 6σ resolution, normal plot, displacement regression", &setup});

}  // namespace
}  // namespace mtp::cli
