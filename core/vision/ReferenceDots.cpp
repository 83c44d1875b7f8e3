#include "mtp/vision/ReferenceDots.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <opencv2/imgproc.hpp>

#include "mtp/geometry/Pose2.h"
#include "mtp/vision/VisionErrc.h"

namespace mtp {
namespace {

// Background-subtracted centroid (eq. 4.10 in 2D) in a square window, re-centred twice.
Eigen::Vector2d refineCentroid(const cv::Mat& img, Eigen::Vector2d c, double hw, double background) {
  for (int pass = 0; pass < 3; ++pass) {
    const int u0 = std::max(0, static_cast<int>(std::ceil(c.x() - hw)));
    const int u1 = std::min(img.cols - 1, static_cast<int>(std::floor(c.x() + hw)));
    const int v0 = std::max(0, static_cast<int>(std::ceil(c.y() - hw)));
    const int v1 = std::min(img.rows - 1, static_cast<int>(std::floor(c.y() + hw)));
    double sw = 0, su = 0, sv = 0;
    for (int v = v0; v <= v1; ++v) {
      const std::uint8_t* row = img.ptr<std::uint8_t>(v);
      for (int u = u0; u <= u1; ++u) {
        const double w = row[u] - background;
        sw += w;
        su += w * u;
        sv += w * v;
      }
    }
    if (!(sw > 0)) break;
    c = {su / sw, sv / sw};
  }
  return c;
}

// 8-connected components of a sparse 0/1 mask by flood fill (single-threaded; the mask is a
// small window with a few blobs, where cv::connectedComponentsWithStats' set-up dominates).
struct Blob {
  int area = 0;
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();  // mask px
};

std::vector<Blob> blobsOf(cv::Mat& mask) {
  std::vector<Blob> out;
  std::vector<cv::Point> stack;
  for (int v = 0; v < mask.rows; ++v) {
    std::uint8_t* row = mask.ptr<std::uint8_t>(v);
    for (int u = 0; u < mask.cols; ++u) {
      if (u + 8 <= mask.cols) {  // skip 8 empty pixels at a time
        std::uint64_t word;
        std::memcpy(&word, row + u, 8);
        if (word == 0) {
          u += 7;
          continue;
        }
      }
      if (row[u] != 1) continue;
      row[u] = 2;
      stack.assign(1, cv::Point(u, v));
      long long su = 0, sv = 0;
      int area = 0;
      while (!stack.empty()) {
        const cv::Point p = stack.back();
        stack.pop_back();
        ++area;
        su += p.x;
        sv += p.y;
        for (int dv = -1; dv <= 1; ++dv) {
          const int y = p.y + dv;
          if (y < 0 || y >= mask.rows) continue;
          std::uint8_t* r = mask.ptr<std::uint8_t>(y);
          for (int du = -1; du <= 1; ++du) {
            const int x = p.x + du;
            if (x < 0 || x >= mask.cols || r[x] != 1) continue;
            r[x] = 2;
            stack.emplace_back(x, y);
          }
        }
      }
      out.push_back({area, Eigen::Vector2d(static_cast<double>(su) / area, static_cast<double>(sv) / area)});
    }
  }
  return out;
}

}  // namespace

Result<ReferenceDotsFit> findReferenceDots(const cv::Mat& img, const Eigen::Vector2d& x0,
                                           std::span<const double> candidates, const DotSearchContext& ctx) {
  const auto& dots = ctx.layout.referenceElements;
  const int nd = static_cast<int>(dots.size());
  if (nd < 2) return Result<ReferenceDotsFit>::fail(VisionErrc::NoDots, "layout has fewer than 2 reference elements");
  const double s0 = ctx.camera.umPerPx();
  const double tol = ctx.magnificationTolerance;
  std::vector<Eigen::Vector2d> offsets;  // nominal image offsets in the LCD frame, px
  double maxOff = 0, minSpacing = std::numeric_limits<double>::max();
  for (const auto& d : dots) {
    offsets.emplace_back(d[0] * ctx.lcd.pitchHUm / s0, d[1] * ctx.lcd.pitchVUm / s0);
    maxOff = std::max(maxOff, offsets.back().norm());
  }
  for (int i = 0; i < nd; ++i)
    for (int j = i + 1; j < nd; ++j) minSpacing = std::min(minSpacing, (offsets[i] - offsets[j]).norm());
  const double cellPx = std::max(ctx.lcd.pitchHUm, ctx.lcd.pitchVUm) / s0;
  const double radius = (maxOff + cellPx) * (1 + tol) + 3 * ctx.blurSigmaPx;
  const cv::Rect roi =
      cv::Rect(static_cast<int>(std::floor(x0.x() - radius)), static_cast<int>(std::floor(x0.y() - radius)),
               static_cast<int>(2 * radius + 2), static_cast<int>(2 * radius + 2)) &
      cv::Rect(0, 0, img.cols, img.rows);
  if (roi.area() <= 0) return Result<ReferenceDotsFit>::fail(VisionErrc::NoDots, "dot search window outside the image");

  // Candidate blobs: pixels above threshold outside both line bands.
  cv::Mat mask;
  cv::compare(img(roi), ctx.threshold, mask, cv::CMP_GT);  // 255 where bright (vectorised)
  for (int v = 0; v < roi.height; ++v) {
    std::uint8_t* m = mask.ptr<std::uint8_t>(v);
    for (int u = 0; u < roi.width; ++u) {
      if (u + 8 <= roi.width) {  // skip 8 dark pixels at a time
        std::uint64_t word;
        std::memcpy(&word, m + u, 8);
        if (word == 0) {
          u += 7;
          continue;
        }
      }
      if (m[u] == 0) continue;
      const Eigen::Vector2d p(roi.x + u, roi.y + v);
      const bool onLine =
          std::abs(ctx.lineX.distance(p)) <= ctx.halfWidthX || std::abs(ctx.lineY.distance(p)) <= ctx.halfWidthY;
      m[u] = onLine ? 0 : 1;
    }
  }
  const double dotArea = ctx.lcd.pitchHUm * ctx.lcd.pitchVUm * ctx.lcd.rowFill / (s0 * s0);
  const double hw = 0.5 * cellPx * (1 + tol) + 2.5 * ctx.blurSigmaPx + 0.5;
  std::vector<Eigen::Vector2d> blobs;
  for (const Blob& b : blobsOf(mask)) {
    if (b.area < 2 || b.area > 8 * dotArea + 40) continue;
    const Eigen::Vector2d c(roi.x + b.centroid.x(), roi.y + b.centroid.y());
    blobs.push_back(refineCentroid(img, c, hw, ctx.background));
  }
  if (static_cast<int>(blobs.size()) < nd)
    return Result<ReferenceDotsFit>::fail(
        VisionErrc::NoDots, "found " + std::to_string(blobs.size()) + " of " + std::to_string(nd) + " reference dots");

  ReferenceDotsFit best;
  best.residualPx = std::numeric_limits<double>::infinity();
  best.runnerUpResidualPx = std::numeric_limits<double>::infinity();
  bool have = false;
  for (double th : candidates) {
    const Eigen::Matrix2d r = rotation(th);
    std::vector<Eigen::Vector2d> q(nd);
    for (int i = 0; i < nd; ++i) q[i] = r * offsets[i];
    double m = 1;
    Eigen::Vector2d e = Eigen::Vector2d::Zero();
    std::vector<int> match(nd, -1);
    bool complete = false;
    double rms = std::numeric_limits<double>::infinity();
    for (int pass = 0; pass < 3; ++pass) {
      std::fill(match.begin(), match.end(), -1);
      complete = true;
      for (int i = 0; i < nd && complete; ++i) {
        const Eigen::Vector2d pred = x0 + e + m * q[i];
        double bd = 0.4 * minSpacing * m;
        for (int b = 0; b < static_cast<int>(blobs.size()); ++b) {
          const double dd = (blobs[b] - pred).norm();
          if (dd < bd && std::find(match.begin(), match.end(), b) == match.end()) {
            bd = dd;
            match[i] = b;
          }
        }
        complete = match[i] >= 0;
      }
      if (!complete) break;
      // LS for scale m and shift e: blob_i ≈ x0 + e + m·q_i.
      Eigen::Vector2d bm = Eigen::Vector2d::Zero(), qm = Eigen::Vector2d::Zero();
      for (int i = 0; i < nd; ++i) {
        bm += blobs[match[i]];
        qm += q[i];
      }
      bm /= nd;
      qm /= nd;
      double num = 0, den = 0;
      for (int i = 0; i < nd; ++i) {
        num += (blobs[match[i]] - bm).dot(q[i] - qm);
        den += (q[i] - qm).squaredNorm();
      }
      m = std::clamp(den > 0 ? num / den : 1.0, 1.0 / (1 + tol), 1 + tol);
      e = bm - x0 - m * qm;
      double ss = 0;
      for (int i = 0; i < nd; ++i) ss += (blobs[match[i]] - x0 - e - m * q[i]).squaredNorm();
      rms = std::sqrt(ss / nd);
    }
    // The common shift is at most a stripe plus centroid biases of the dot's stripes.
    const bool plausible =
        complete && rms < std::max(1.0, 0.08 * minSpacing) && e.norm() < ctx.lcd.pitchHUm / s0 * 0.75 + 1.5;
    if (!plausible) {
      if (complete) best.runnerUpResidualPx = std::min(best.runnerUpResidualPx, rms);
      continue;
    }
    if (rms < best.residualPx) {
      if (have) best.runnerUpResidualPx = std::min(best.runnerUpResidualPx, best.residualPx);
      best.residualPx = rms;
      best.theta = wrapPi(th);
      best.scale = m;
      best.centroids.resize(nd);
      for (int i = 0; i < nd; ++i) best.centroids[i] = blobs[match[i]];
      have = true;
    } else {
      best.runnerUpResidualPx = std::min(best.runnerUpResidualPx, rms);
    }
  }
  if (!have) return Result<ReferenceDotsFit>::fail(VisionErrc::NoDots, "reference dots do not match the layout");
  return best;
}

Result<MagnificationFit> solveMagnification(std::span<const Eigen::Vector2d> dotsPx, double theta,
                                            const CameraModel& camera, const LcdGeometry& lcd,
                                            const TargetLayout& layout, bool dissertationPairs) {
  const auto& el = layout.referenceElements;
  const int n = static_cast<int>(std::min(dotsPx.size(), el.size()));
  if (n < 2) return Result<MagnificationFit>::fail(VisionErrc::BadLayout, "need at least 2 reference dots");
  // eq. 4.31: P̂ = S·R(−θ)·P, sensor µm in LCD-aligned axes.
  const Eigen::Matrix2d rinv = rotation(-theta);
  std::vector<Eigen::Vector2d> ph(n);
  for (int i = 0; i < n; ++i) ph[i] = camera.pixelUm * (rinv * dotsPx[i]);
  const double h = lcd.pitchHUm;
  Eigen::MatrixXd b;
  Eigen::VectorXd w;
  if (dissertationPairs && n == 4) {
    // P1, P2: top pair (smaller dy) left→right; P3, P4: bottom pair (eq. 4.32).
    std::vector<int> order{0, 1, 2, 3};
    std::sort(order.begin(), order.end(),
              [&](int a, int c) { return el[a][1] != el[c][1] ? el[a][1] < el[c][1] : el[a][0] < el[c][0]; });
    const auto& p1 = el[order[0]];
    const auto& p2 = el[order[1]];
    const auto& p3 = el[order[2]];
    const auto& p4 = el[order[3]];
    if (p1[1] != p2[1] || p3[1] != p4[1] || p1[0] == p2[0] || p3[0] == p4[0] || p3[1] == p1[1])
      return solveMagnification(dotsPx, theta, camera, lcd, layout, false);
    const Eigen::Vector2d& q1 = ph[order[0]];
    const Eigen::Vector2d& q2 = ph[order[1]];
    const Eigen::Vector2d& q3 = ph[order[2]];
    const Eigen::Vector2d& q4 = ph[order[3]];
    const double dY1 = p3[1] - p1[1];
    b.resize(4, 2);
    w.resize(4);
    b << q2.x() - q1.x(), 0, q4.x() - q3.x(), 0, q3.y() - q1.y(), -dY1, q4.y() - q2.y(), -dY1;  // eq. 4.35
    w << -(p2[0] - p1[0]) * h, -(p4[0] - p3[0]) * h, 0, 0;
  } else {
    Eigen::Vector2d pm = Eigen::Vector2d::Zero(), dm = Eigen::Vector2d::Zero();
    for (int i = 0; i < n; ++i) {
      pm += ph[i];
      dm += Eigen::Vector2d(el[i][0], el[i][1]);
    }
    pm /= n;
    dm /= n;
    b.resize(2 * n, 2);
    w.resize(2 * n);
    for (int i = 0; i < n; ++i) {
      b(2 * i, 0) = ph[i].x() - pm.x();
      b(2 * i, 1) = 0;
      w(2 * i) = -(el[i][0] - dm.x()) * h;
      b(2 * i + 1, 0) = ph[i].y() - pm.y();
      b(2 * i + 1, 1) = -(el[i][1] - dm.y());
      w(2 * i + 1) = 0;
    }
  }
  const Eigen::Matrix2d btb = b.transpose() * b;
  if (!(std::abs(btb.determinant()) > 1e-12))
    return Result<MagnificationFit>::fail(VisionErrc::BadLayout, "reference dots have no spread in X or in Y");
  const Eigen::Vector2d v = -btb.ldlt().solve(b.transpose() * w);  // eq. 4.36
  if (!(v[0] > 0) || !(v[1] > 0))
    return Result<MagnificationFit>::fail(VisionErrc::BadLayout, "reference dots give a non-positive magnification");
  return MagnificationFit{v[0], v[1]};
}

}  // namespace mtp
