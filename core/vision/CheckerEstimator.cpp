#include "mtp/vision/CheckerEstimator.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "EstimatorInternals.h"
#include "mtp/vision/CoarseLines.h"
#include "mtp/vision/GaussianLogFit.h"

namespace mtp {
namespace {

using namespace detail;

Result<PoseEstimate> fail(const char* code, std::string message) {
  return Result<PoseEstimate>::fail(code, std::move(message));
}

// Dark and lit levels of a checker frame (both cover large areas): 10 % and 90 % quantiles.
struct CheckerLevels {
  double dark = 0, lit = 0, noise = 1;
};

CheckerLevels levels(const cv::Mat& img) {
  std::array<std::uint32_t, 256> hist{};
  const int step = img.total() > 100000 ? 2 : 1;
  std::uint64_t n = 0;
  for (int v = 0; v < img.rows; v += step) {
    const std::uint8_t* row = img.ptr<std::uint8_t>(v);
    for (int u = 0; u < img.cols; u += step) ++hist[row[u]];
  }
  for (auto h : hist) n += h;
  auto q = [&](double f) {
    double acc = 0;
    for (int i = 0; i < 256; ++i) {
      acc += hist[i];
      if (acc >= f * static_cast<double>(n)) return static_cast<double>(i);
    }
    return 255.0;
  };
  CheckerLevels l;
  l.dark = q(0.10);
  l.lit = q(0.90);
  l.noise = std::max(0.5, (q(0.10) - q(0.02)) / 1.48);
  return l;
}

// Level crossings of `mid` along one row/column of a float image → sub-pixel points.
void scanCrossings(const float* data, std::ptrdiff_t stride, int len, int margin, double mid, double fixed,
                   bool alongU, std::vector<Eigen::Vector2d>& out) {
  for (int i = margin; i + 1 < len - margin; ++i) {
    const double a = data[i * stride] - mid, b = data[(i + 1) * stride] - mid;
    if ((a < 0) == (b < 0)) continue;
    const double x = i + a / (a - b);
    out.push_back(alongU ? Eigen::Vector2d(x, fixed) : Eigen::Vector2d(fixed, x));
  }
}

}  // namespace

CheckerEstimator::CheckerEstimator(EstimatorConfig config) : config_(std::move(config)) {}

Result<PoseEstimate> CheckerEstimator::estimate(const cv::Mat& gray8, EstimateOverlay* overlay) {
  const auto& opt = config_.options;
  if (gray8.empty()) return fail("bad_format", "empty frame");
  if (gray8.type() != CV_8UC1) return fail("bad_format", "frame is not 8-bit single-channel (convert with toGray8)");
  if (gray8.cols < opt.minSidePx || gray8.rows < opt.minSidePx)
    return fail("too_small", "frame " + std::to_string(gray8.cols) + "x" + std::to_string(gray8.rows) +
                                 " is smaller than " + std::to_string(opt.minSidePx) + " px per side");
  if (static_cast<long long>(gray8.cols) * gray8.rows > opt.maxPixels)
    return fail("too_large", "frame has more than " + std::to_string(opt.maxPixels) + " pixels");
  if (overlay) overlay->clear();
  const cv::Mat& img = gray8;
  const CheckerLevels lv = levels(img);
  if (lv.dark >= 245) return fail("saturated", "frame is saturated");
  if (lv.lit - lv.dark < std::max(15.0, 8.0 * lv.noise))
    return fail("no_target", "no checker: lit and dark areas differ by " + std::to_string(lv.lit - lv.dark) + " DN");

  // Texture suppression: a box of one LCD pixel (in image px) averages the black matrix and the
  // stripe pattern away, and being symmetric it leaves the equivalent step of each edge in place.
  const double s0 = config_.camera.umPerPx();
  const int k = std::max(1, 2 * static_cast<int>(std::lround(0.5 * (std::min(config_.lcd.pitchHUm, config_.lcd.pitchVUm) / s0 - 1))) + 1);
  img.convertTo(gradU_, CV_32F);
  cv::blur(gradU_, gradV_, cv::Size(k, k), cv::Point(-1, -1), cv::BORDER_REPLICATE);
  const cv::Mat& smooth = gradV_;
  const double mid = 0.5 * (lv.dark + lv.lit);

  // Coarse edges: crossings of the mid level on a grid of rows and columns.
  points_.clear();
  const int margin = k;
  const int rowStep = std::max(2, img.rows / 160), colStep = std::max(2, img.cols / 160);
  for (int v = margin; v < img.rows - margin; v += rowStep)
    scanCrossings(smooth.ptr<float>(v), 1, img.cols, margin, mid, v, true, points_);
  for (int u = margin; u < img.cols - margin; u += colStep)
    scanCrossings(smooth.ptr<float>(0) + u, static_cast<std::ptrdiff_t>(smooth.step[0] / sizeof(float)), img.rows, margin,
                  mid, u, false, points_);
  auto coarse = findPerpendicularLines(points_, 2.5, 12, 0.2 * std::min(img.cols, img.rows));
  if (!coarse.ok()) return fail(coarse.error().code.c_str(), coarse.error().message);
  Eigen::Vector2d x0 = coarse->intersection();
  if (!insideImage(x0, img.cols, img.rows)) return fail("intersection_outside", "the edges intersect outside the image");
  double theta = std::atan2(coarse->a.direction.y(), coarse->a.direction.x());

  PoseEstimate pe;
  const double blurMax = opt.maxBlurSigmaPx;
  if (!opt.dissertationMethod) {
    // Each band bin: centroid of the directional derivative of the smoothed image across the
    // edge = position of the equivalent ideal step (∫x·I' = step position for flat ends).
    const double h = 0.5 * k + 2.5 * std::min(blurMax, 2.0) + 1.5;
    const double binLen = 4.0;
    const double aMax = std::hypot(img.cols, img.rows) + 2;
    std::vector<Bin> binsA, binsB;
    std::vector<BinPoint> ptsA, ptsB;
    JointFit jf;
    int passes = 0;
    bool converged = false;
    for (int pass = 0; pass < std::max(1, opt.refinePasses); ++pass) {
      passes = pass + 1;
      const Eigen::Vector2d tA(std::cos(theta), std::sin(theta)), tB(-tA.y(), tA.x());
      const double excl = h + 0.5 * k + 1.5;
      BandLine la{tA, tB, 0, h, excl}, lb{tB, -tA, 0, h, excl};
      auto grad = [&](const Eigen::Vector2d& n) {
        return [&smooth, n](int u, int v) {
          if (u < 1 || v < 1 || u >= smooth.cols - 1 || v >= smooth.rows - 1) return 0.0;
          const float* r = smooth.ptr<float>(v);
          const double gu = 0.5 * (r[u + 1] - r[u - 1]);
          const double gv = 0.5 * (smooth.ptr<float>(v + 1)[u] - smooth.ptr<float>(v - 1)[u]);
          return n.x() * gu + n.y() * gv;
        };
      };
      accumulateBand(img.cols, img.rows, x0, la, binLen, aMax, binsA, grad(la.n));
      accumulateBand(img.cols, img.rows, x0, lb, binLen, aMax, binsB, grad(lb.n));
      binPoints(binsA, 2 * h * binLen, ptsA, true);
      binPoints(binsB, 2 * h * binLen, ptsB, true);
      if (ptsA.size() < 6 || ptsB.size() < 6) return fail("one_line", "too little of one edge is visible for the fit");
      jf = jointPerpendicularFit(ptsA, ptsB);
      if (!jf.ok) return fail("fit_failed", "edge fit is degenerate");
      theta += jf.sol[2];
      const Eigen::Vector2d nA(-std::sin(theta), std::cos(theta)), nB(-std::cos(theta), -std::sin(theta));
      x0 += jf.sol[0] * nA + jf.sol[1] * nB;
      converged = std::abs(jf.sol[2]) < 1e-7 && std::abs(jf.sol[0]) < 1e-4 && std::abs(jf.sol[1]) < 1e-4;
      if (converged && pass >= 1) break;
    }
    pe.quality.pointsLine1 = static_cast<int>(std::count(jf.keepA.begin(), jf.keepA.end(), 1));
    pe.quality.pointsLine2 = static_cast<int>(std::count(jf.keepB.begin(), jf.keepB.end(), 1));
    pe.quality.rejectedPoints = jf.rejected;
    pe.quality.residualRmsPx = jf.rms;
    pe.quality.newtonIterations = passes;
    pe.quality.converged = converged;
    if (overlay) {
      const Eigen::Vector2d tA(std::cos(theta), std::sin(theta)), tB(-tA.y(), tA.x());
      overlay->line1 = {x0, tA};
      overlay->line2 = {x0, tB};
      for (std::size_t i = 0; i < ptsA.size(); ++i)
        (jf.keepA[i] ? overlay->points1 : overlay->rejected).push_back(x0 + ptsA[i].a * tA + ptsA[i].d * tB);
      for (std::size_t i = 0; i < ptsB.size(); ++i)
        (jf.keepB[i] ? overlay->points2 : overlay->rejected).push_back(x0 + ptsB[i].a * tB - ptsB[i].d * tA);
    }
  } else {
    // Dissertation: Prewitt gradient, valid edges (Fig 4.21), Gaussian log-fit (appendix C).
    cv::Mat gu, gv;
    const cv::Mat kx = (cv::Mat_<float>(3, 3) << -1, 0, 1, -1, 0, 1, -1, 0, 1);
    cv::filter2D(gradU_, gu, CV_32F, kx, cv::Point(-1, -1), 0, cv::BORDER_REPLICATE);
    cv::filter2D(gradU_, gv, CV_32F, kx.t(), cv::Point(-1, -1), 0, cv::BORDER_REPLICATE);
    gu = cv::abs(gu);
    gv = cv::abs(gv);
    double gmax = 0;
    cv::minMaxLoc(gu, nullptr, &gmax);
    double gmaxV = 0;
    cv::minMaxLoc(gv, nullptr, &gmaxV);
    const double low = opt.noiseThresholdDn >= 0 ? opt.noiseThresholdDn : std::max(4.0, 6.0 * 3.0 * lv.noise);
    const double excl = 3.0 * k;
    std::vector<Eigen::Vector2d> ds1, ds2;
    std::vector<double> xs, ys;
    auto classify = [&](const Eigen::Vector2d& p) {
      if ((p - x0).norm() < excl) return;
      const double da = std::abs(coarse->a.distance(p)), db = std::abs(coarse->b.distance(p));
      if (da < 3.0 && da < db) ds1.push_back(p);
      else if (db < 3.0) ds2.push_back(p);
    };
    // One valid edge per row/column: the run above the low threshold holding the largest peak.
    auto scan = [&](const float* g, std::ptrdiff_t stride, int len, int fixed, bool alongU, double gm) {
      int bestS = -1, bestE = -1;
      double bestPeak = 0.5 * gm;
      int i = 1;
      while (i < len - 1) {
        if (g[i * stride] <= low) { ++i; continue; }
        const int s = i;
        double peak = 0;
        while (i < len - 1 && g[i * stride] > low) peak = std::max<double>(peak, g[i++ * stride]);
        if (i >= len - 1) break;
        if (peak > bestPeak) { bestPeak = peak; bestS = s; bestE = i; }
      }
      if (bestS < 0 || bestE - bestS < 3) return;
      xs.clear();
      ys.clear();
      for (int j = bestS; j < bestE; ++j) { xs.push_back(j); ys.push_back(g[j * stride]); }
      auto gf = fitGaussianLog(xs, ys);
      if (!gf.ok() || gf->mean < bestS - 1 || gf->mean > bestE) return;
      classify(alongU ? Eigen::Vector2d(gf->mean, fixed) : Eigen::Vector2d(fixed, gf->mean));
    };
    for (int v = 1; v < img.rows - 1; ++v) scan(gu.ptr<float>(v), 1, img.cols, v, true, gmax);
    for (int u = 1; u < img.cols - 1; ++u)
      scan(gv.ptr<float>(0) + u, static_cast<std::ptrdiff_t>(gv.step[0] / sizeof(float)), img.rows, u, false, gmaxV);
    if (ds1.size() < 6 || ds2.size() < 6) return fail("one_line", "too few valid edges on one of the lines");
    const DissertationLines dl = fitDissertationLines(ds1, ds2, theta, x0, opt.maxNewtonIterations, opt.newtonEpsilon);
    if (!dl.valid) return fail("fit_failed", "edge fit is degenerate");
    x0 = dl.intersection;
    theta = dl.thetaA;
    pe.quality.pointsLine1 = static_cast<int>(ds1.size());
    pe.quality.pointsLine2 = static_cast<int>(ds2.size());
    pe.quality.residualRmsPx = dl.rmsPx;
    pe.quality.newtonIterations = dl.iterations;
    pe.quality.converged = dl.converged;
    if (overlay) {
      const Eigen::Vector2d tA(std::cos(theta), std::sin(theta)), tB(-tA.y(), tA.x());
      overlay->line1 = {x0, tA};
      overlay->line2 = {x0, tB};
      overlay->points1 = ds1;
      overlay->points2 = ds2;
    }
  }
  if (!insideImage(x0, img.cols, img.rows)) return fail("intersection_outside", "the edges intersect outside the image");
  if (overlay) overlay->intersection = x0;
  pe.xPx = x0.x();
  pe.yPx = x0.y();
  pe.thetaRad = wrapPeriod(theta, kPi / 2);
  pe.thetaAbsolute = false;
  pe.invMagnification = config_.camera.invMagnification;
  pe.lcdPitchVUm = config_.lcd.pitchVUm;
  const double s = config_.camera.umPerPx();
  const Eigen::Vector2d rel = rotation(-pe.thetaRad) * (x0 - config_.camera.principalPoint()) * s;
  pe.xUm = rel.x();
  pe.yUm = rel.y();
  pe.quality.contrastDn = lv.lit - lv.dark;
  pe.quality.noiseDn = lv.noise;
  return pe;
}

}  // namespace mtp
