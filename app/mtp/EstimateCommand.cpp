// `mtp estimate [--method crosshair|checker|grid] [--setup SETUP.json] [--dissertation] [--matched] IMAGE...`:
// one JSON object per image (JSON Lines, input order), issue 3's contract.
#include <chrono>
#include <filesystem>
#include <opencv2/core.hpp>

#include "CliSupport.h"
#include "CommandRegistry.h"
#include "mtp/vision/FrameInput.h"
#include "mtp/vision/PoseEstimator.h"
#include "mtp/vision/VisionErrc.h"

namespace mtp::cli {
namespace {

struct EstimateArgs {
  std::string setup;
  std::string method;
  bool dissertation = false;
  bool noDots = false;
  bool matched = false;
  std::vector<std::string> images;
};

nlohmann::json qualityJson(const EstimateQuality& q) {
  return {{"points_line1", q.pointsLine1},
          {"points_line2", q.pointsLine2},
          {"rejected_points", q.rejectedPoints},
          {"residual_rms_px", q.residualRmsPx},
          {"newton_iterations", q.newtonIterations},
          {"converged", q.converged},
          {"dots_found", q.dotsFound},
          {"dot_residual_px", q.dotResidualPx},
          {"line_width_px1", q.lineWidthPx1},
          {"line_width_px2", q.lineWidthPx2},
          {"contrast_dn", q.contrastDn},
          {"noise_dn", q.noiseDn}};
}

Runner setup(CLI::App& sub) {
  auto a = std::make_shared<EstimateArgs>();
  sub.add_option("--setup", a->setup, "setup or profile JSON (default: built-in default setup)");
  sub.add_option("--method", a->method,
                 "crosshair (Method 1), checker (Method 2) or grid (the dense target); default: the setup's pattern")
      ->check(CLI::IsMember({"crosshair", "checker", "grid"}));
  sub.add_flag("--dissertation", a->dissertation, "run the dissertation's method literally (for comparison)");
  sub.add_flag("--no-dots", a->noDots, "do not measure the reference dots");
  sub.add_flag("--matched", a->matched, "Method 1: matched (ML) line profile instead of the band centroid");
  sub.add_option("IMAGE", a->images, "image files")->required();
  return [a] {
    const Setup s = setupOrDefault(a->setup);
    EstimatorConfig cfg{s.camera, s.lcd, s.target, {}};
    const TargetPattern pattern = a->method.empty() ? s.target.pattern : *targetPatternFromName(a->method);
    cfg.options.method = pattern == TargetPattern::Checker ? EstimatorMethod::Checker
                         : pattern == TargetPattern::Grid  ? EstimatorMethod::Grid
                                                           : EstimatorMethod::Crosshair;
    // The grid estimator reads the grid: a setup drawn with another pattern is told it is one.
    if (pattern == TargetPattern::Grid) cfg.layout.pattern = TargetPattern::Grid;
    cfg.options.dissertationMethod = a->dissertation;
    cfg.options.measureDots = !a->noDots;
    if (a->matched) cfg.options.matchedProfile = true;
    PoseEstimator estimator(cfg);
    for (const std::string& file : a->images) {
      nlohmann::json out{{"file", file}};
      // One line per input whatever it is: a bad one (a folder, unreadable) does not stop the rest.
      std::error_code ec;
      Result<cv::Mat> img = Result<cv::Mat>::fail(VisionErrc::Unreadable, "cannot open " + file);
      if (std::filesystem::is_directory(file, ec)) {
        img = Result<cv::Mat>::fail(VisionErrc::Unreadable, file + " is a directory, not an image");
      } else {
        try {
          img = readGray8(file);
        } catch (const std::exception& e) {
          img = Result<cv::Mat>::fail(VisionErrc::Unreadable, "cannot read " + file + ": " + e.what());
        }
      }
      if (!img.ok()) {
        out["ok"] = false;
        out["error"] = img.error().name();
        out["message"] = img.error().message;
        printJsonLine(out);
        continue;
      }
      const auto t0 = std::chrono::steady_clock::now();
      auto r = estimator.estimate(*img);
      const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      if (!r.ok()) {
        out["ok"] = false;
        out["error"] = r.error().name();
        out["message"] = r.error().message;
        out["time_ms"] = ms;
        printJsonLine(out);
        continue;
      }
      out["ok"] = true;
      out["x_px"] = r->xPx;
      out["y_px"] = r->yPx;
      out["theta_rad"] = r->thetaRad;
      out["theta_absolute"] = r->thetaAbsolute;
      out["inv_magnification"] = r->invMagnification;
      if (r->dotsMeasured) out["lcd_pitch_v_um"] = r->lcdPitchVUm;
      out["dots_measured"] = r->dotsMeasured;
      out["x_um"] = r->xUm;
      out["y_um"] = r->yUm;
      // The frame's own uncertainty: covariance of (x_px, y_px, theta_rad) and σ in LCD µm / rad.
      nlohmann::json cov = nlohmann::json::array();
      for (int i = 0; i < 3; ++i) cov.push_back({r->covPx(i, 0), r->covPx(i, 1), r->covPx(i, 2)});
      out["cov_px"] = cov;
      out["sigma_um"] = {{"x", r->sigmaXUm}, {"y", r->sigmaYUm}, {"theta_rad", r->sigmaThetaRad}};
      out["quality"] = qualityJson(r->quality);
      out["time_ms"] = ms;
      printJsonLine(out);
    }
    return 0;
  };
}

const bool kRegistered = registerCommand({"estimate", "Estimate the target pose in image files (JSON Lines)", &setup});

}  // namespace
}  // namespace mtp::cli
