#include "mtp/vision/CrosshairEstimator.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "EstimatorInternals.h"
#include "MatchedBandProfile.h"
#include "mtp/geometry/Pose2.h"
#include "mtp/vision/Centroid.h"
#include "mtp/vision/CoarseLines.h"
#include "mtp/vision/FrameStatistics.h"
#include "mtp/vision/PerpendicularLineFit.h"
#include "mtp/vision/ReferenceDots.h"
#include "mtp/vision/VisionErrc.h"

namespace mtp {
namespace {

using namespace detail;

// Band half-width = kBandSigmas · (profile σ) + margin: wide enough to hold the line, narrow enough to keep
// background noise (which enters the centroid weighted by its distance) out.
constexpr double kBandSigmas = 2.0;
constexpr double kBandMarginPx = 0.5;
// The matched pass reads its bands this much wider than the centroid's: its weights μ'/v vanish in
// the tails, so the wider band only adds the outer edge pixels' information (1 px instead of 0.5
// adds nothing: 6σ 0.3224 / 0.2940 vs 0.3219 / 0.2937 µm over 400 static frames, 4 % more work).
constexpr double kMatchedBandExtraPx = 0.5;
// The matched pass takes over from the centroid passes once a centroid pass moved the lines by
// less than this (the remaining error is a fraction of that step; the matched step's own error
// from a start ε off is O(ε³/σ²), see matchedStep).
constexpr double kMatchedStartPx = 0.05;
constexpr double kMatchedStartRad = 1e-4;
// Centroid passes that only lead the matched pass there read every kMatchedLeadStep-th image
// line (their noise, ~0.01 px, is far inside kMatchedStartPx; 6σ unchanged over 1600 frames),
// and the matched pass measures its profile μ on at most every kMatchedProfileStep-th line (fewer
// where that step would alias with the line's slope; μ is averaged over the whole band: 6σ X
// 0.3200 → 0.3219 µm over 400 static frames against every 2nd line, 5 % less work).
constexpr int kMatchedLeadStep = 4;
constexpr int kMatchedProfileStep = 4;
// Image-line subsampling of the first (wide) refinement pass.
constexpr int kFirstPassStep = 4;
// Parametric-profile passes (EstimatorOptions::modelProfile): band half-width w/2 + this many σ
// of the shape (the weights μ'/v are < 1e-3 of their peak there), at most this many steps, done
// once a step moves the lines by less than these.
constexpr double kShapeBandSigmas = 3.0;
constexpr int kShapeMaxSteps = 4;
constexpr double kShapeConvergedPx = 0.01;
constexpr double kShapeConvergedRad = 1e-4;

Result<PoseEstimate> fail(std::error_code code, std::string message) {
  return Result<PoseEstimate>::fail(code, std::move(message));
}

// Expected geometry of the target in the image, from the setup (nominal magnification).
struct Expected {
  double sPx = 1;             // LCD µm per image px (nominal)
  double widthX = 1;          // lit row height (the LCD-X line's width), px
  double widthY = 1;          // lit stripe width (the LCD-Y line's width), px
  double maxWidth = 1;        // widest line allowed incl. magnification tolerance, px
  double dotRegion = 0;       // along-line half-length that may hold reference dots, px
  double dotClearance = 1e9;  // perpendicular distance below which a band may touch a dot, px
};

Expected expectedGeometry(const EstimatorConfig& c) {
  Expected e;
  e.sPx = c.camera.umPerPx();
  const double tol = c.options.magnificationTolerance;
  e.widthX = c.lcd.rowFill * c.lcd.pitchVUm / e.sPx;
  e.widthY = c.lcd.stripeFill * c.lcd.stripePitchUm() / e.sPx;
  e.maxWidth = std::max(e.widthX, e.widthY) * (1 + tol);
  if (!c.layout.referenceElements.empty()) {
    double along = 0, perp = 1e9;
    for (const auto& d : c.layout.referenceElements) {
      const double ax = std::abs(d[0]) * c.lcd.pitchHUm, ay = std::abs(d[1]) * c.lcd.pitchVUm;
      along = std::max({along, ax, ay});
      perp = std::min({perp, ax, ay});
    }
    const double cell = std::max(c.lcd.pitchHUm, c.lcd.pitchVUm);
    e.dotRegion = (along + cell) * (1 + tol) / e.sPx + 2 * c.options.maxBlurSigmaPx;
    e.dotClearance = (perp - 0.5 * cell) / (1 + tol) / e.sPx - 2 * c.options.maxBlurSigmaPx;
  }
  return e;
}

// The two lines' shapes from their band widths sd (box ⊗ blur ⊗ pixel: sd² = w²/12 + σ_b² + 1/12):
// a common magnification factor k on the nominal widths, k² = 12·(sd_X² − sd_Y²) / (w_X² − w_Y²)
// when the nominal widths differ enough to tell (within the magnification tolerance), and the blur
// from the narrower line. The shape's σ is √(σ_b² + 1/12) (the pixel's width as a Gaussian).
struct LineShapes {
  LineShape x, y;
};
LineShapes lineShapes(const Expected& ex, double sdX, double sdY, double tol) {
  const double wx = ex.widthX, wy = ex.widthY;
  double k2 = 1;
  if (std::abs(wx * wx - wy * wy) > 0.5 * std::max(wx * wx, wy * wy))
    k2 = std::clamp(12 * (sdX * sdX - sdY * sdY) / (wx * wx - wy * wy), 1 / ((1 + tol) * (1 + tol)),
                    (1 + tol) * (1 + tol));
  const bool xNarrow = wx < wy;
  const double sdN = xNarrow ? sdX : sdY, wN = std::sqrt(k2) * (xNarrow ? wx : wy);
  const double blur2 = std::max(0.09, sdN * sdN - wN * wN / 12 - 1.0 / 12);
  const double sg = std::sqrt(blur2 + 1.0 / 12);
  return {{std::sqrt(k2) * wx, sg}, {std::sqrt(k2) * wy, sg}};
}

// Bright runs along one row/column → centroid points (eq. 4.10 over the run ± 2 px).
void scanRuns(const std::uint8_t* data, std::ptrdiff_t stride, int len, double thr, double bg, int maxRun, double fixed,
              bool alongU, int offset, std::vector<Eigen::Vector2d>& out, int& wideRuns) {
  const int t = static_cast<int>(std::floor(thr));  // pixel > thr  ⇔  pixel > ⌊thr⌋ for integers
  // Contiguous rows: skip 8 background pixels at a time. For t < 127, a byte x of the word has
  // x > t  ⇔  bit 7 of (x + 127 − t) or of x is set (no carry crosses bytes: x + 127 − t ≤ 254 for x ≤ 127).
  const bool swar = stride == 1 && t >= 0 && t < 127;
  const std::uint64_t ones = 0x0101010101010101ull, high = 0x8080808080808080ull;
  const std::uint64_t add = ones * static_cast<std::uint64_t>(127 - std::clamp(t, 0, 126));
  int i = 0;
  while (i < len) {
    if (swar) {
      while (i + 8 <= len) {
        std::uint64_t x;
        std::memcpy(&x, data + i, 8);
        if ((((x & ~high) + add) | x) & high) break;
        i += 8;
      }
      if (i >= len) break;
    }
    if (data[i * stride] <= t) {
      ++i;
      continue;
    }
    const int start = i;
    while (i < len && data[i * stride] > t) ++i;
    const int end = i;
    if (end - start > maxRun) {
      ++wideRuns;
      continue;
    }
    if (start == 0 || end == len) continue;  // touches the border: centroid would be biased
    const int b = std::max(0, start - 2), e = std::min(len, end + 2);
    const double c = intensityCentroid(data, stride, b, e, bg);
    if (!std::isfinite(c)) continue;
    out.push_back(alongU ? Eigen::Vector2d(c + offset, fixed) : Eigen::Vector2d(fixed, c + offset));
  }
}

}  // namespace

CrosshairEstimator::CrosshairEstimator(EstimatorConfig config) : config_(std::move(config)) {}

Result<PoseEstimate> CrosshairEstimator::estimate(const cv::Mat& gray8, EstimateOverlay* overlay) {
  const auto& opt = config_.options;
  if (gray8.empty()) return fail(VisionErrc::BadFormat, "empty frame");
  if (gray8.type() != CV_8UC1)
    return fail(VisionErrc::BadFormat, "frame is not 8-bit single-channel (convert with toGray8)");
  if (gray8.cols < opt.minSidePx || gray8.rows < opt.minSidePx)
    return fail(VisionErrc::TooSmall, "frame " + std::to_string(gray8.cols) + "x" + std::to_string(gray8.rows) +
                                          " is smaller than " + std::to_string(opt.minSidePx) + " px per side");
  if (static_cast<long long>(gray8.cols) * gray8.rows > opt.maxPixels)
    return fail(VisionErrc::TooLarge, "frame has more than " + std::to_string(opt.maxPixels) + " pixels");
  const cv::Mat* img = &gray8;
  if (config_.layout.polarity == TargetPolarity::BlackOnWhite) {
    cv::bitwise_not(gray8, inverted_);
    img = &inverted_;
  }
  if (overlay) overlay->clear();
  auto r = opt.dissertationMethod ? estimateDissertation(*img, overlay) : estimateImproved(*img, overlay);
  if (r.ok()) {
    previous_ = Eigen::Vector2d(r->xPx, r->yPx);
  } else {
    previous_.reset();
    track_.reset();
  }
  return r;
}

namespace {

// Shared front end: frame statistics, thresholds and coarse perpendicular lines.
struct FrontEnd {
  FrameStatistics stats;
  double threshold = 0;
  CoarseLinePair coarse;
  Eigen::Vector2d x0 = Eigen::Vector2d::Zero();
};

// Frame statistics and the transition threshold; refuses saturated and target-less frames.
Result<FrontEnd> frameLevels(const cv::Mat& img) {
  FrontEnd f;
  f.stats = measureFrame(img);
  if (f.stats.saturatedFraction > 0.5 || f.stats.background >= 250)
    return Result<FrontEnd>::fail(VisionErrc::Saturated, "frame is saturated (background at the top of the range)");
  const double contrast = f.stats.high - f.stats.background;
  if (contrast < std::max(15.0, 8.0 * f.stats.noise))
    return Result<FrontEnd>::fail(VisionErrc::NoTarget,
                                  "no target: contrast " + std::to_string(static_cast<int>(contrast)) +
                                      " DN against noise " + std::to_string(f.stats.noise) + " DN");
  f.threshold = f.stats.background + std::max(6.0 * f.stats.noise, 0.3 * contrast);
  return f;
}

Result<FrontEnd> frontEnd(const cv::Mat& img, const EstimatorConfig& cfg, const Expected& ex,
                          const std::optional<Eigen::Vector2d>& previous, std::vector<Eigen::Vector2d>& pts) {
  const auto& opt = cfg.options;
  auto levels = frameLevels(img);
  if (!levels.ok()) return levels;
  FrontEnd f = *levels;
  const int maxRun = static_cast<int>(std::ceil(1.5 * (ex.maxWidth + 4 * opt.maxBlurSigmaPx)));
  cv::Rect roi(0, 0, img.cols, img.rows);
  if (opt.trackRoi && previous) {
    const int h = static_cast<int>(opt.roiHalfSizePx);
    roi = cv::Rect(static_cast<int>(previous->x()) - h, static_cast<int>(previous->y()) - h, 2 * h, 2 * h) & roi;
  }
  // Attempts: sparse scan lines (≈ 32 per direction: plenty for two lines crossing the frame),
  // then the dense scan (≈ 96) when the sparse points do not give the pair (short or faint lines);
  // with a tracking ROI that failed, the same two over the whole frame; then the faint-line
  // retries below. Each step moves on or returns.
  bool dense = false, smoothed = false;
  cv::Mat smooth;
  const cv::Mat* src = &img;
  double thr = f.threshold;
  int runLimit = maxRun;
  for (;;) {
    pts.clear();
    int wide = 0;
    const int lines = dense ? 96 : 32;
    const int rowStep = std::max(2, roi.height / lines), colStep = std::max(2, roi.width / lines);
    for (int v = roi.y; v < roi.y + roi.height; v += rowStep)
      scanRuns(src->ptr<std::uint8_t>(v) + roi.x, 1, roi.width, thr, f.stats.background, runLimit, v, true, roi.x, pts,
               wide);
    for (int u = roi.x; u < roi.x + roi.width; u += colStep)
      scanRuns(src->ptr<std::uint8_t>(roi.y) + u, static_cast<std::ptrdiff_t>(src->step[0]), roi.height, thr,
               f.stats.background, runLimit, u, false, roi.y, pts, wide);
    const double minExtent = 0.2 * std::min(roi.width, roi.height);
    auto c = findPerpendicularLines(pts, 2.0, 12, minExtent);
    if (c.ok()) {
      f.coarse = std::move(c.value());
      f.x0 = f.coarse.intersection();
      if (!(f.x0.x() >= -0.5 && f.x0.x() <= img.cols - 0.5 && f.x0.y() >= -0.5 && f.x0.y() <= img.rows - 0.5))
        return Result<FrontEnd>::fail(VisionErrc::IntersectionOutside, "the lines intersect outside the image");
      return f;
    }
    if (!dense) {
      dense = true;
      continue;
    }
    const bool full = roi.width == img.cols && roi.height == img.rows;
    if (!full) {
      roi = cv::Rect(0, 0, img.cols, img.rows);
      dense = false;
      continue;
    }
    if (c.error().code == VisionErrc::OneLine && !smoothed) {
      // One line found, the other below the threshold: the lit stripe (one sub-pixel, 1/3 of the
      // row's light per unit length, less under heavy blur) can peak below 30 % of the brightest
      // line or spot's contrast (held-out-style frame: gain 148, σ 1.66 px, stripe peak ≈ 42 DN
      // against a 160 DN contrast). Once more at 12 % of the contrast (still ≥ 6σ of the noise).
      const double contrast = f.stats.high - f.stats.background;
      const double faint = f.stats.background + std::max(6.0 * f.stats.noise, 0.12 * contrast);
      if (faint < f.threshold - 1) {
        thr = f.threshold = faint;  // the same dense full-frame scan
        continue;
      }
      // Still one line, the other within 6σ of the noise per pixel (gain 139, read noise 8 DN,
      // σ 1.77 px: a blue stripe's peak ≈ 4σ): the coarse search on a 5×5 box average (noise / 5,
      // the line's peak ≈ 0.7 ×, runs 4 px longer). The refinement reads the frame itself.
      cv::blur(img, smooth, cv::Size(5, 5), cv::Point(-1, -1), cv::BORDER_REPLICATE);
      src = &smooth;
      thr = f.stats.background + std::max(6.0 * f.stats.noise / 5, 0.12 * contrast);
      runLimit = maxRun + 4;
      smoothed = true;
      continue;
    }
    if (c.error().code == VisionErrc::NoTarget && wide >= 12)
      return Result<FrontEnd>::fail(VisionErrc::LineTooWide, "bright bands are wider than the setup's lines allow");
    return Result<FrontEnd>::fail(c.error().code, c.error().message);
  }
}

// Fills θ (absolute with dots), M⁻¹, V, µm coordinates. θ_x: direction of the LCD-X line.
void finishPose(const cv::Mat& img, const EstimatorConfig& cfg, const FrontEnd& f, PoseEstimate& pe, double thetaX,
                bool lineIdentityKnown, double blurSigma, const ImageLine& lx, const ImageLine& ly, double hx,
                double hy, EstimateOverlay* overlay) {
  const auto& opt = cfg.options;
  pe.invMagnification = cfg.camera.invMagnification;
  pe.lcdPitchVUm = cfg.lcd.pitchVUm;
  pe.thetaRad = wrapPeriod(thetaX, kPi / 2);
  pe.thetaAbsolute = false;
  if (opt.measureDots && !cfg.layout.referenceElements.empty()) {
    DotSearchContext ctx{
        cfg.camera, cfg.lcd, cfg.layout, opt.magnificationTolerance, f.stats.background, f.threshold, blurSigma, lx,
        ly,         hx,      hy};
    std::vector<double> cands;
    if (lineIdentityKnown)
      cands = {thetaX, thetaX + kPi};
    else
      cands = {thetaX, thetaX + kPi / 2, thetaX + kPi, thetaX - kPi / 2};
    auto dots = findReferenceDots(img, Eigen::Vector2d(pe.xPx, pe.yPx), cands, ctx);
    if (dots.ok() && dots->runnerUpResidualPx > 2.0 * dots->residualPx) {
      pe.thetaRad = dots->theta;
      pe.thetaAbsolute = true;
      pe.quality.dotsFound = static_cast<int>(dots->centroids.size());
      pe.quality.dotResidualPx = dots->residualPx;
      auto mag =
          solveMagnification(dots->centroids, dots->theta, cfg.camera, cfg.lcd, cfg.layout, opt.dissertationMethod);
      if (mag.ok()) {
        pe.dotsMeasured = true;
        pe.invMagnification = mag->invMagnification;
        pe.lcdPitchVUm = mag->pitchVUm;
      }
      if (overlay) overlay->dots = dots->centroids;
    }
  }
  const double s = cfg.camera.pixelUm * pe.invMagnification;
  const Eigen::Vector2d rel =
      rotation(-pe.thetaRad) * (Eigen::Vector2d(pe.xPx, pe.yPx) - cfg.camera.principalPoint()) * s;
  pe.xUm = rel.x();
  pe.yUm = rel.y();
  setPoseSigmas(pe, cfg.camera.principalPoint(), s);
  pe.quality.contrastDn = f.stats.high - f.stats.background;
  pe.quality.noiseDn = f.stats.noise;
}

}  // namespace

Result<PoseEstimate> CrosshairEstimator::estimateImproved(const cv::Mat& img, EstimateOverlay* overlay) {
  const auto& opt = config_.options;
  const Expected ex = expectedGeometry(config_);
  const double h0 = 0.5 * ex.maxWidth + 2.5 * opt.maxBlurSigmaPx + 1;
  // Tracking (closed loop): start from the previous frame's lines and bands, skipping the line
  // search and the wide first pass. Any doubt (fit fails, a large first correction, no
  // convergence) falls back to the cold path on the same frame.
  const bool tracked = opt.trackRoi && track_.has_value();
  Result<FrontEnd> fe = tracked ? frameLevels(img) : frontEnd(img, config_, ex, previous_, points_);
  if (!fe.ok()) return fail(fe.error().code, fe.error().message);
  const FrontEnd& f = *fe;
  auto cold = [&]() {
    track_.reset();
    return estimateImproved(img, overlay);
  };

  // Refinement in a frame centred on the current intersection: line A has direction θ,
  // line B = A rotated by +90°. Each pass: band centroids per bin, then the joint
  // perpendicular-constrained least squares d̄ = Δc + δ·ā (small rotation δ, eq. 4.11 linearised).
  double theta = tracked ? track_->theta : std::atan2(f.coarse.a.direction.y(), f.coarse.a.direction.x());
  Eigen::Vector2d x0 = tracked ? track_->x0 : f.x0;
  double hA = tracked ? track_->hA : h0, hB = tracked ? track_->hB : h0, sdA = 0, sdB = 0;
  const int firstPass = tracked ? 1 : 0;
  double nextHA = hA, nextHB = hB;
  const double binLen = 4.0;
  std::vector<Bin> binsA, binsB;
  std::vector<BinPoint> ptsA, ptsB;
  PoseEstimate pe;
  int passes = 0;
  bool converged = false;
  JointFit jf;
  const double bg = f.stats.background;
  // Matched per-bin positions (MatchedBandProfile) on bands 1 px wider than the centroid's, then
  // the same joint fit on the ML bin points. It replaces the centroid passes once those are
  // within kMatchedStartPx / kMatchedStartRad of the lines. From a line ε off, the profile
  // symmetrised about the current line is μ + ε²μ''/2 (even) and the data's odd part is −εμ' +
  // O(ε³), so the one Gauss-Newton step returns ε(1 + O(ε²/σ²)). False (the estimate unchanged):
  // the band does not sample the profile finely, or the step is implausibly large.
  const double readVar = std::max(0.25, f.stats.noiseFine * f.stats.noiseFine + 1.0 / 12);  // + 8-bit rounding
  Eigen::Vector3d lastStep = Eigen::Vector3d::Zero();
  MatchedBandProfile profA, profB;
  std::vector<BinPoint> mA, mB;
  // parametric: the profile is the line's shape model (LineShape: its width and blur from the band
  // passes' widths), not the frame's measured profile.
  auto matchedStep = [&](bool parametric) {
    const Eigen::Vector2d tA(std::cos(theta), std::sin(theta)), tB(-tA.y(), tA.x());
    // Along-line LCD period (nominal M⁻¹): the lit row (LCD X) repeats its R/G/B stripes every
    // pitch_h, the lit stripe (LCD Y) its rows every pitch_v; which line is which by their widths
    // as below (irrelevant for square pixels).
    bool aIsX = sdA >= sdB;
    if (ex.widthX < ex.widthY) aIsX = !aIsX;
    LineShape shA, shB;
    double mhA = std::min(h0, hA + kMatchedBandExtraPx), mhB = std::min(h0, hB + kMatchedBandExtraPx);
    if (parametric) {
      const LineShapes sh = lineShapes(ex, aIsX ? sdA : sdB, aIsX ? sdB : sdA, opt.magnificationTolerance);
      shA = aIsX ? sh.x : sh.y;
      shB = aIsX ? sh.y : sh.x;
      mhA = std::min(h0, 0.5 * shA.widthPx + kShapeBandSigmas * shA.sigmaPx);
      mhB = std::min(h0, 0.5 * shB.widthPx + kShapeBandSigmas * shB.sigmaPx);
    }
    BandLine la{tA, tB, 0, mhA, mhB + 1.5}, lb{tB, -tA, 0, mhB, mhA + 1.5};
    if (mhA >= ex.dotClearance) la.exclusion = std::max(la.exclusion, ex.dotRegion);
    if (mhB >= ex.dotClearance) lb.exclusion = std::max(lb.exclusion, ex.dotRegion);
    const double pX = config_.lcd.pitchHUm / ex.sPx, pY = config_.lcd.pitchVUm / ex.sPx;
    const double perA = aIsX ? pX : pY, perB = aIsX ? pY : pX;
    if (!profA.binPoints(img, bg, readVar, opt.shotNoiseDnPerDn, x0, la, binLen, mA, kMatchedProfileStep, perA,
                         parametric ? &shA : nullptr) ||
        !profB.binPoints(img, bg, readVar, opt.shotNoiseDnPerDn, x0, lb, binLen, mB, kMatchedProfileStep, perB,
                         parametric ? &shB : nullptr) ||
        mA.size() < 6 || mB.size() < 6)
      return false;
    const JointFit mf = jointPerpendicularFit(mA, mB);
    if (!mf.ok || std::abs(mf.sol[0]) > 0.2 || std::abs(mf.sol[1]) > 0.2 || std::abs(mf.sol[2]) > 1e-3) return false;
    theta += mf.sol[2];
    const Eigen::Vector2d nA(-std::sin(theta), std::cos(theta)), nB(-std::cos(theta), -std::sin(theta));
    x0 += mf.sol[0] * nA + mf.sol[1] * nB;
    jf = mf;
    ptsA.swap(mA);
    ptsB.swap(mB);
    lastStep = mf.sol;
    return true;
  };
  // The parametric steps to their fixed point (each is one Gauss-Newton step of a model whose
  // width and blur are estimates: it returns the error times the model's slope error).
  auto shapeSteps = [&]() {
    for (int it = 0; it < kShapeMaxSteps; ++it) {
      if (!matchedStep(true)) return it > 0;
      if (std::abs(lastStep[0]) < kShapeConvergedPx && std::abs(lastStep[1]) < kShapeConvergedPx &&
          std::abs(lastStep[2]) < kShapeConvergedRad)
        break;
    }
    return true;
  };
  bool matchedTried = !opt.matchedProfile && !opt.modelProfile;
  int passEnd = firstPass + std::max(1, opt.refinePasses);
  for (int pass = firstPass; pass < passEnd; ++pass) {
    passes = pass + 1 - firstPass;
    const Eigen::Vector2d tA(std::cos(theta), std::sin(theta)), tB(-tA.y(), tA.x());
    BandLine la{tA, tB, 0, hA, hB + 1.5}, lb{tB, -tA, 0, hB, hA + 1.5};
    if (hA >= ex.dotClearance) la.exclusion = std::max(la.exclusion, ex.dotRegion);
    if (hB >= ex.dotClearance) lb.exclusion = std::max(lb.exclusion, ex.dotRegion);
    // Pass 0 (wide band, only a first correction and the profile widths) reads every
    // kFirstPassStep-th image line with bins that much longer: same pixels per bin, a fraction of
    // the cost; so do the passes that lead the matched pass (kMatchedLeadStep). Passes that make
    // the estimate (centroid only, or the matched pass refused) read every pixel of their bands.
    BandSums sa, sb;
    const int leadStep = matchedTried ? 1 : kMatchedLeadStep;
    for (int step = pass == 0 ? kFirstPassStep : leadStep;; step = 1) {
      const double bl = binLen * step;
      accumulateIntensityBand(img, bg, x0, la, bl, binsA, step);
      accumulateIntensityBand(img, bg, x0, lb, bl, binsB, step);
      sa = binPoints(binsA, 2 * hA * binLen, ptsA);
      sb = binPoints(binsB, 2 * hB * binLen, ptsB);
      if (step == 1 || (ptsA.size() >= 6 && ptsB.size() >= 6)) break;  // short lines: every image line
    }
    if (ptsA.size() < 6 || ptsB.size() < 6) {
      if (tracked) return cold();
      return fail(VisionErrc::OneLine, "too little of one line is visible for the fit");
    }
    sdA = sa.sd();
    sdB = sb.sd();
    jf = jointPerpendicularFit(ptsA, ptsB);
    if (!jf.ok) {
      if (tracked) return cold();
      return fail(VisionErrc::FitFailed, "line fit is degenerate");
    }
    // A tracked start more than a fraction of the narrow band away: the bands may have cut the lines.
    if (tracked && pass == firstPass &&
        (std::abs(jf.sol[0]) > 1.0 || std::abs(jf.sol[1]) > 1.0 || std::abs(jf.sol[2]) > 2e-3))
      return cold();
    // Apply: rotate by δ, move the intersection to the new lines' crossing.
    const double delta = jf.sol[2];
    theta += delta;
    const Eigen::Vector2d nA(-std::sin(theta), std::cos(theta)), nB(-std::cos(theta), -std::sin(theta));
    x0 += jf.sol[0] * nA + jf.sol[1] * nB;
    // Bands from the measured profile widths. Tracked: the bands stay those of the previous
    // frame during this one (each pass is then a pure fixed-point step on the same data), and
    // this frame's widths are handed to the next.
    nextHA = std::clamp(kBandSigmas * sdA + kBandMarginPx, 2.5, h0);
    nextHB = std::clamp(kBandSigmas * sdB + kBandMarginPx, 2.5, h0);
    if (!tracked) {
      hA = nextHA;
      hB = nextHB;
    }
    converged = std::abs(delta) < 1e-5 && std::abs(jf.sol[0]) < 2e-3 && std::abs(jf.sol[1]) < 2e-3;
    const bool nearLines = std::abs(delta) < kMatchedStartRad && std::abs(jf.sol[0]) < kMatchedStartPx &&
                           std::abs(jf.sol[1]) < kMatchedStartPx;
    // The profile fit takes over near the lines, or after the last lead pass (a frame on which the
    // subsampled centroid wanders, as a spot at a band's edge makes it, would otherwise end on it;
    // a tracked start that is still moving goes cold instead).
    if (!matchedTried && pass >= 1 && (nearLines || pass + 1 == passEnd)) {
      if (!nearLines && tracked) return cold();
      matchedTried = true;
      if ((opt.matchedProfile && matchedStep(false)) || (opt.modelProfile && shapeSteps())) {
        converged = true;
        break;
      }
      passEnd += 2;  // the centroid finishes instead: two more (full) passes for the subsampled lead
    }
    if (converged && pass >= 1) break;
  }
  if (tracked && !converged) return cold();
  track_ = Track{x0, theta, nextHA, nextHB};
  const std::vector<char>& keepA = jf.keepA;
  const std::vector<char>& keepB = jf.keepB;
  const double rms = jf.rms;
  const int rejected = jf.rejected;
  if (!(x0.x() >= -0.5 && x0.x() <= img.cols - 0.5 && x0.y() >= -0.5 && x0.y() <= img.rows - 0.5))
    return fail(VisionErrc::IntersectionOutside, "the lines intersect outside the image");

  // Which line is the lit row (LCD X) and which the lit stripe (LCD Y): their widths.
  const double pix2 = 1.0 / 12.0, blur2 = opt.maxBlurSigmaPx * opt.maxBlurSigmaPx;
  const double tol = 1 + opt.magnificationTolerance;
  const double maxSdX = std::sqrt(std::pow(ex.widthX * tol, 2) / 12 + blur2 + pix2);
  const double maxSdY = std::sqrt(std::pow(ex.widthY * tol, 2) / 12 + blur2 + pix2);
  bool aIsX = sdA >= sdB;
  const bool distinct = std::max(ex.widthX, ex.widthY) > 1.3 * std::min(ex.widthX, ex.widthY) &&
                        std::max(sdA, sdB) > 1.08 * std::min(sdA, sdB);
  if (ex.widthX < ex.widthY) aIsX = !aIsX;
  const double sdX = aIsX ? sdA : sdB, sdY = aIsX ? sdB : sdA;
  const double sdMax = std::max(sdX, sdY);
  // 1.25: room for noise in the profile's second moment; the blur allowance is already in maxSd.
  if (sdMax > 1.25 * std::max(maxSdX, maxSdY))
    return fail(VisionErrc::LineTooWide,
                "lines are far wider than the setup allows (σ " + std::to_string(sdMax) + " px)");
  // Blur estimate from the narrower line: σ² = sd² − w²/12 − 1/12.
  const double blur = std::sqrt(std::max(0.25, sdY * sdY - ex.widthY * ex.widthY / 12 - pix2));

  pe.xPx = x0.x();
  pe.yPx = x0.y();
  // The final fit's covariance (its points are ptsA / ptsB, measured about the lines before its step).
  pe.covPx = poseCovariance(jointFitCovariance(ptsA, ptsB, keepA, keepB, jf.sol), theta);
  pe.quality.pointsLine1 =
      static_cast<int>(std::count(aIsX ? keepA.begin() : keepB.begin(), aIsX ? keepA.end() : keepB.end(), 1));
  pe.quality.pointsLine2 =
      static_cast<int>(std::count(aIsX ? keepB.begin() : keepA.begin(), aIsX ? keepB.end() : keepA.end(), 1));
  pe.quality.rejectedPoints = rejected;
  pe.quality.residualRmsPx = rms;
  pe.quality.newtonIterations = passes;
  pe.quality.converged = converged;
  pe.quality.lineWidthPx1 = sdX;
  pe.quality.lineWidthPx2 = sdY;
  const Eigen::Vector2d tA(std::cos(theta), std::sin(theta)), tB(-tA.y(), tA.x());
  const ImageLine lineA{x0, tA}, lineB{x0, tB};
  const double thetaX = aIsX ? theta : theta + kPi / 2;
  if (overlay) {
    overlay->line1 = aIsX ? lineA : lineB;
    overlay->line2 = aIsX ? lineB : lineA;
    overlay->intersection = x0;
    overlay->exclusionRadiusPx = hA + 1.5;
    auto toImg = [&](const std::vector<BinPoint>& ps, const std::vector<char>& keep, const Eigen::Vector2d& t,
                     const Eigen::Vector2d& n, std::vector<Eigen::Vector2d>& out) {
      for (std::size_t i = 0; i < ps.size(); ++i)
        (keep[i] ? out : overlay->rejected).push_back(x0 + ps[i].a * t + ps[i].d * n);
    };
    toImg(ptsA, keepA, tA, tB, aIsX ? overlay->points1 : overlay->points2);
    toImg(ptsB, keepB, tB, -tA, aIsX ? overlay->points2 : overlay->points1);
  }
  finishPose(img, config_, f, pe, thetaX, distinct, blur, aIsX ? lineA : lineB, aIsX ? lineB : lineA,
             (aIsX ? hA : hB) + 1, (aIsX ? hB : hA) + 1, overlay);
  return pe;
}

Result<PoseEstimate> CrosshairEstimator::estimateDissertation(const cv::Mat& img, EstimateOverlay* overlay) {
  const auto& opt = config_.options;
  const Expected ex = expectedGeometry(config_);
  auto fe = frontEnd(img, config_, ex, previous_, points_);
  if (!fe.ok()) return fail(fe.error().code, fe.error().message);
  const FrontEnd& f = *fe;
  // Remark 4.1: low-intensity threshold slightly above the noise of the black regions.
  const double noiseThr = opt.noiseThresholdDn >= 0 ? f.stats.background + opt.noiseThresholdDn
                                                    : f.stats.background + std::max(4.0 * f.stats.noise, 3.0);
  const double peakMin = f.stats.background + 0.5 * (f.stats.high - f.stats.background);
  const int maxRun = static_cast<int>(std::ceil(1.5 * (ex.maxWidth + 4 * opt.maxBlurSigmaPx)));
  // Early θ̂ from the coarse lines decides which transitions are searched (20°/70° rule).
  const double thA = wrapPeriod(std::atan2(f.coarse.a.direction.y(), f.coarse.a.direction.x()), kPi / 2);
  const double absDeg = std::abs(thA) * 180 / kPi;
  const bool both = absDeg <= 20 || absDeg >= 70;
  const double excl = std::max(ex.dotRegion, 2 * ex.maxWidth + 6);
  std::vector<Eigen::Vector2d> ds1, ds2;  // DS1: line a, DS2: line b
  auto classify = [&](const Eigen::Vector2d& p) {
    if ((p - f.x0).norm() < excl) return;  // neighbourhood of the intersection
    const double da = std::abs(f.coarse.a.distance(p)), db = std::abs(f.coarse.b.distance(p));
    if (da < 2.0 && da < db)
      ds1.push_back(p);
    else if (db < 2.0)
      ds2.push_back(p);
  };
  // Transitions of interest: runs above the noise threshold reaching the bright level; centroid
  // of eq. 4.10 over the run's pixels above the threshold.
  auto scan = [&](const std::uint8_t* data, std::ptrdiff_t stride, int len, int fixed, bool alongU) {
    int i = 0;
    while (i < len) {
      if (data[i * stride] <= noiseThr) {
        ++i;
        continue;
      }
      const int start = i;
      int peak = 0;
      while (i < len && data[i * stride] > noiseThr) peak = std::max<int>(peak, data[i++ * stride]);
      if (i - start > maxRun || peak < peakMin || start == 0 || i == len) continue;
      const double c = thresholdedCentroid(data, stride, start, i, noiseThr);
      if (std::isfinite(c)) classify(alongU ? Eigen::Vector2d(c, fixed) : Eigen::Vector2d(fixed, c));
    }
  };
  for (int v = 0; v < img.rows; ++v) scan(img.ptr<std::uint8_t>(v), 1, img.cols, v, true);
  if (both)
    for (int u = 0; u < img.cols; ++u)
      scan(img.ptr<std::uint8_t>(0) + u, static_cast<std::ptrdiff_t>(img.step[0]), img.rows, u, false);
  if (ds1.size() < 6 || ds2.size() < 6)
    return fail(VisionErrc::OneLine, "too few transition points on one of the lines");
  const DissertationLines dl = fitDissertationLines(ds1, ds2, thA, f.x0, opt.maxNewtonIterations, opt.newtonEpsilon);
  if (!dl.valid) return fail(VisionErrc::FitFailed, "line fit is degenerate");
  const Eigen::Vector2d x0 = dl.intersection;
  if (!insideImage(x0, img.cols, img.rows))
    return fail(VisionErrc::IntersectionOutside, "the lines intersect outside the image");
  const double thetaA = dl.thetaA;
  PoseEstimate pe;
  pe.xPx = x0.x();
  pe.yPx = x0.y();
  pe.quality.residualRmsPx = dl.rmsPx;
  pe.quality.newtonIterations = dl.iterations;
  pe.quality.converged = dl.converged;
  pe.covPx = pointLinesCovariance(ds1, ds2, x0, thetaA);
  // Which of DS1/DS2 is the lit row: the mean run width is not kept here, so use the coarse
  // widths only through the dots (θ candidates every π/2).
  pe.quality.pointsLine1 = static_cast<int>(ds1.size());
  pe.quality.pointsLine2 = static_cast<int>(ds2.size());
  const Eigen::Vector2d tA(std::cos(thetaA), std::sin(thetaA)), tB(-tA.y(), tA.x());
  const ImageLine la{x0, tA}, lb{x0, tB};
  if (overlay) {
    overlay->line1 = la;
    overlay->line2 = lb;
    overlay->points1 = ds1;
    overlay->points2 = ds2;
    overlay->intersection = x0;
    overlay->exclusionRadiusPx = excl;
  }
  const double h = 0.5 * ex.maxWidth + 2 * opt.maxBlurSigmaPx + 1;
  finishPose(img, config_, f, pe, thetaA, false, 1.0, la, lb, h, h, overlay);
  return pe;
}

}  // namespace mtp
