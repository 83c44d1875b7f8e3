#include "mtp/calib/CameraTargetCheck.h"
#include "mtp/calib/CalibErrc.h"

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <sstream>

namespace mtp {
namespace {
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
  c.options.measureDots = false;
  return c;
}
// Level below which `fraction` of the histogram's mass lies.
double percentile(const std::array<double, 256>& h, double fraction) {
  double total = 0;
  for (double v : h) total += v;
  if (total <= 0) return 0;
  double acc = 0;
  for (int i = 0; i < 256; ++i) {
    acc += h[static_cast<std::size_t>(i)];
    if (acc >= fraction * total) return i;
  }
  return 255;
}
double saturated(const std::array<double, 256>& h) {
  double total = 0, sat = 0;
  for (int i = 0; i < 256; ++i) {
    total += h[static_cast<std::size_t>(i)];
    if (i >= kSaturatedLevelDn) sat += h[static_cast<std::size_t>(i)];
  }
  return total > 0 ? sat / total : 0;
}
const char* polarityName(int p) { return p == 0 ? "white_on_black" : "black_on_white"; }
}  // namespace

double CameraTargetCheck::contrastPercent(double iMax, double iMin) {
  return iMax + iMin > 0 ? (iMax - iMin) / (iMax + iMin) * 100.0 : 0.0;
}

CameraTargetCheck::CameraTargetCheck(CalibrationRig& rig, CameraTargetOptions options)
    : rig_(rig), options_(options), estimator_(estimatorConfig(rig.setup())), original_(rig.layout()) {}

std::vector<PreflightCheck> CameraTargetCheck::preflight() {
  std::vector<PreflightCheck> checks;
  checks.push_back({"e-stop reset", !rig_.eStopEngaged(),
                    rig_.eStopEngaged() ? "the emergency stop is latched; reset it first" : "not engaged"});
  checks.push_back({"travel free", true, "no stage motion in this check"});
  PreflightCheck cam{"camera delivers frames", false, ""};
  if (!rig_.camera() || !rig_.targetSink()) {
    cam.message = !rig_.camera() ? "no camera" : "no target display";
  } else if (auto shown = rig_.showTarget(rig_.centrePlacement()); !shown) {
    cam.message = shown.error().message;
  } else if (auto f = rig_.capture(); !f) {
    cam.message = f.error().message;
  } else {
    cam.ok = true;
    cam.message = std::to_string(f->gray.cols) + "×" + std::to_string(f->gray.rows) + " frame";
  }
  checks.push_back(cam);
  return checks;
}

Status CameraTargetCheck::showPolarity(int p) {
  TargetLayout l = original_;
  l.polarity = p == 0 ? TargetPolarity::WhiteOnBlack : TargetPolarity::BlackOnWhite;
  if (auto s = rig_.setLayout(l); !s) return s;
  auto shown = rig_.showTarget(rig_.centrePlacement());
  if (!shown) return shown.error();
  EstimatorConfig c = estimatorConfig(rig_.setup());
  c.layout = l;
  estimator_ = CrosshairEstimator(c);
  return Ok{};
}

Status CameraTargetCheck::start() {
  pol_ = {};
  current_ = 0;
  haveLine_ = false;
  done_ = false;
  started_ = true;
  original_ = rig_.layout();
  return showPolarity(0);
}

Result<bool> CameraTargetCheck::step() {
  if (!started_) return Result<bool>::fail(CalibErrc::NotStarted, "start() first");
  if (done_) return true;
  rig_.tick();
  auto f = rig_.capture();
  if (!f) return f.error();
  Polarity& p = pol_[static_cast<std::size_t>(current_)];
  const cv::Mat& g = f->gray;
  for (int r = 0; r < g.rows; ++r) {
    const auto* row = g.ptr<std::uint8_t>(r);
    for (int c = 0; c < g.cols; ++c) p.histogram[row[c]] += 1;
  }
  cv::Mat lap;
  cv::Laplacian(g, lap, CV_64F);
  cv::Scalar mean, sd;
  cv::meanStdDev(lap, mean, sd);
  p.laplacianVar += sd[0] * sd[0];
  if (auto e = estimator_.estimate(g); e) {
    p.lineSigmaPx += 0.5 * (e->quality.lineWidthPx1 + e->quality.lineWidthPx2);
    ++p.estimates;
    if (!haveLine_) {
      haveLine_ = true;
      line_ = {e->xPx, e->yPx, e->thetaRad};
    }
  }
  if (haveLine_) {
    // Extreme level across the vertical line (one lit / dark stripe column), away from the
    // intersection and the dots: the line's own I_max (white) or I_min (black) of eq. 4.8.
    const Eigen::Vector2d c(line_[0], line_[1]);
    const Eigen::Vector2d along(-std::sin(line_[2]), std::cos(line_[2]));
    const Eigen::Vector2d across(std::cos(line_[2]), std::sin(line_[2]));
    for (double t : {-80.0, -65.0, -50.0, -35.0, 35.0, 50.0, 65.0, 80.0}) {
      double extreme = current_ == 0 ? -1 : 1e9;
      bool inside = true;
      for (double o = -4; o <= 4.001; o += 0.5) {
        const Eigen::Vector2d q = c + t * along + o * across;
        if (q.x() < 0 || q.y() < 0 || q.x() > g.cols - 2 || q.y() > g.rows - 2) {
          inside = false;
          break;
        }
        const int x0 = static_cast<int>(q.x()), y0 = static_cast<int>(q.y());
        const double fx = q.x() - x0, fy = q.y() - y0;
        const double v = (1 - fy) * ((1 - fx) * g.at<std::uint8_t>(y0, x0) + fx * g.at<std::uint8_t>(y0, x0 + 1)) +
                         fy * ((1 - fx) * g.at<std::uint8_t>(y0 + 1, x0) + fx * g.at<std::uint8_t>(y0 + 1, x0 + 1));
        extreme = current_ == 0 ? std::max(extreme, v) : std::min(extreme, v);
      }
      if (inside) {
        p.lineLevel += extreme;
        ++p.lineSamples;
      }
    }
  }
  ++p.frames;
  if (p.frames >= options_.framesPerPolarity) {
    if (current_ == 0) {
      current_ = 1;
      if (auto s = showPolarity(1); !s) return s.error();
    } else {
      done_ = true;
      if (auto s = rig_.setLayout(original_); !s) return s.error();
      if (auto s = rig_.showTarget(rig_.centrePlacement()); !s) return s.error();
      return true;
    }
  }
  return false;
}

double CameraTargetCheck::progress() const {
  const double total = 2.0 * options_.framesPerPolarity;
  return done_ ? 1.0 : (pol_[0].frames + pol_[1].frames) / total;
}

std::string exposureVerdict(double saturatedFraction, double targetDn, const CameraTargetOptions& options) {
  if (saturatedFraction > options.maxSaturatedFraction) return "saturated: reduce exposure or LCD brightness";
  if (targetDn < options.minTargetDn) return "dim: increase exposure";
  return "ok";
}

std::string CameraTargetCheck::phase() const {
  if (done_) return "done";
  if (!started_) return "to do";
  return std::string(current_ == 0 ? "white on black" : "black on white") + ": frame " +
         std::to_string(pol_[static_cast<std::size_t>(current_)].frames + 1) + " / " +
         std::to_string(options_.framesPerPolarity);
}

void CameraTargetCheck::abort() {
  rig_.stop();
  if (started_ && !done_) {
    // Best effort on the way out: abort() reports nothing, and the next procedure sets its own
    // layout and placement before it measures.
    if (rig_.setLayout(original_).ok()) static_cast<void>(rig_.showTarget(rig_.centrePlacement()));
  }
  started_ = false;
}

Result<CalibrationReport> CameraTargetCheck::report() const {
  if (!done_)
    return Result<CalibrationReport>::fail(CalibErrc::NotFinished, "the camera & target check has not finished");
  return makeReport();
}

CalibrationReport CameraTargetCheck::makeReport() const {
  CalibrationReport r;
  r.kind = kind();
  CalibrationPlot hist{"Histograms (mean counts per frame)", "level (DN)", "pixels (log₁₀(1 + n))", {}, false};
  double contrast[2] = {0, 0};
  for (int p = 0; p < 2; ++p) {
    const Polarity& q = pol_[static_cast<std::size_t>(p)];
    const double median = percentile(q.histogram, 0.5);
    const double hi = percentile(q.histogram, 0.999);
    const double lo = percentile(q.histogram, 0.001);
    // I_max / I_min: the line's extreme level vs the background (median); without a line
    // position, the 99.9th / 0.1st percentiles of the histogram.
    const bool line = q.lineSamples > 0;
    const double lineLevel = line ? q.lineLevel / q.lineSamples : 0;
    const double iMax = p == 0 ? (line ? lineLevel : hi) : median;
    const double iMin = p == 0 ? median : (line ? lineLevel : lo);
    contrast[p] = contrastPercent(iMax, iMin);
    const double sat = saturated(q.histogram);
    const double target = p == 0 ? hi : median;
    const double sigma = q.estimates > 0 ? q.lineSigmaPx / q.estimates : std::nan("");
    const double lapVar = q.frames > 0 ? q.laplacianVar / q.frames : 0;
    const std::string exposure = exposureVerdict(sat, target, options_);
    r.result[polarityName(p)] = {
        {"contrast_percent", contrast[p]},
        {"i_max_dn", iMax},
        {"i_min_dn", iMin},
        {"saturated_fraction", sat},
        {"levels_from", line ? "vertical line profile" : "histogram percentiles"},
        {"p99_9_dn", hi},
        {"p0_1_dn", lo},
        {"exposure", exposure},
        {"line_sigma_px", std::isfinite(sigma) ? nlohmann::json(sigma) : nlohmann::json(nullptr)},
        {"laplacian_variance", lapVar},
        {"estimates", q.estimates},
        {"frames", q.frames}};
    r.summary.push_back(std::string(p == 0 ? "white on black" : "black on white") + ": contrast " +
                        fmt(contrast[p], 1) + " % (I_max " + fmt(iMax, 0) + ", I_min " + fmt(iMin, 0) + " DN), " +
                        fmt(sat * 100, 3) + " % saturated, exposure " + exposure +
                        (std::isfinite(sigma) ? ", line σ " + fmt(sigma, 2) + " px" : ", no estimate"));
    PlotSeries s{p == 0 ? "white on black" : "black on white", {}, {}, false};
    for (int i = 0; i < 256; ++i) {
      s.x.push_back(i);
      s.y.push_back(std::log10(1.0 + q.histogram[static_cast<std::size_t>(i)] / std::max(1, q.frames)));
    }
    hist.series.push_back(s);
  }
  const int best = contrast[0] >= contrast[1] ? 0 : 1;
  r.result["recommended_polarity"] = polarityName(best);
  r.result["focus_line_sigma_px"] = r.result[polarityName(0)]["line_sigma_px"];
  r.summary.push_back(std::string("recommended: ") + (best == 0 ? "white target on black" : "black target on white") +
                      " (Table 4.1: 84.7 % vs 65.4 %)");
  r.plots.push_back(hist);
  r.profileValues["target.polarity"] = polarityName(best);
  r.figures = r.result;
  return r;
}

}  // namespace mtp
