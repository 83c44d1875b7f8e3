#include "mtp/vision/CoarseLines.h"
#include "mtp/vision/VisionErrc.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

namespace mtp {
namespace {

// Total least squares line through the points `idx` (principal axis of their scatter).
ImageLine tlsLine(std::span<const Eigen::Vector2d> pts, const std::vector<int>& idx) {
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (int i : idx) mean += pts[i];
  mean /= static_cast<double>(idx.size());
  Eigen::Matrix2d c = Eigen::Matrix2d::Zero();
  for (int i : idx) {
    const Eigen::Vector2d d = pts[i] - mean;
    c += d * d.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(c);
  ImageLine l;
  l.point = mean;
  l.direction = es.eigenvectors().col(1).normalized();
  return l;
}

std::vector<int> inliersOf(std::span<const Eigen::Vector2d> pts, const ImageLine& l, double tol,
                           const std::vector<char>& used) {
  std::vector<int> out;
  for (int i = 0; i < static_cast<int>(pts.size()); ++i)
    if (!used[i] && std::abs(l.distance(pts[i])) <= tol) out.push_back(i);
  return out;
}

double extent(std::span<const Eigen::Vector2d> pts, const ImageLine& l, const std::vector<int>& idx) {
  double lo = std::numeric_limits<double>::max(), hi = -lo;
  for (int i : idx) {
    const double a = l.direction.dot(pts[i] - l.point);
    lo = std::min(lo, a);
    hi = std::max(hi, a);
  }
  return idx.empty() ? 0.0 : hi - lo;
}

}  // namespace

Eigen::Vector2d CoarseLinePair::intersection() const {
  // a.point + s·a.dir = b.point + t·b.dir
  Eigen::Matrix2d m;
  m.col(0) = a.direction;
  m.col(1) = -b.direction;
  const Eigen::Vector2d st = m.inverse() * (b.point - a.point);
  return a.point + st[0] * a.direction;
}

Result<CoarseLinePair> findPerpendicularLines(std::span<const Eigen::Vector2d> pts, double tol, int minPoints,
                                              double minExtentPx, unsigned seed) {
  const int n = static_cast<int>(pts.size());
  if (n < minPoints) return Result<CoarseLinePair>::fail(VisionErrc::NoTarget, "too few bright transitions for a line");
  std::minstd_rand rng(seed);
  std::uniform_int_distribution<int> pick(0, n - 1);
  std::vector<char> none(n, 0);

  // Line a: RANSAC over point pairs.
  int bestCount = 0;
  ImageLine best;
  const int iterations = 80;
  for (int it = 0; it < iterations; ++it) {
    const int i = pick(rng), j = pick(rng);
    const Eigen::Vector2d d = pts[j] - pts[i];
    if (d.norm() < minExtentPx * 0.25 || d.norm() < 4) continue;
    ImageLine l{pts[i], d.normalized()};
    int count = 0;
    for (int k = 0; k < n; ++k) count += std::abs(l.distance(pts[k])) <= tol;
    if (count > bestCount) {
      bestCount = count;
      best = l;
      if (count > 0.45 * n) break;
    }
  }
  if (bestCount < minPoints)
    return Result<CoarseLinePair>::fail(VisionErrc::NoTarget, "no straight line of bright transitions found");
  CoarseLinePair r;
  r.inliersA = inliersOf(pts, best, tol, none);
  r.a = tlsLine(pts, r.inliersA);
  r.inliersA = inliersOf(pts, r.a, tol, none);
  r.a = tlsLine(pts, r.inliersA);
  if (extent(pts, r.a, r.inliersA) < minExtentPx)
    return Result<CoarseLinePair>::fail(VisionErrc::NoTarget, "bright transitions do not form a long enough line");

  // Line b ⟂ a: one point fixes it; count support among the rest.
  std::vector<char> used(n, 0);
  for (int i : r.inliersA) used[i] = 1;
  const Eigen::Vector2d dirB(-r.a.direction.y(), r.a.direction.x());
  std::vector<int> rest;
  for (int i = 0; i < n; ++i)
    if (!used[i]) rest.push_back(i);
  if (static_cast<int>(rest.size()) < minPoints)
    return Result<CoarseLinePair>::fail(VisionErrc::OneLine, "only one line of the cross-hairs was found");
  // Project the rest on a's direction: b is where they pile up.
  std::vector<double> proj;
  proj.reserve(rest.size());
  for (int i : rest) proj.push_back(r.a.direction.dot(pts[i] - r.a.point));
  std::vector<double> sorted = proj;
  std::sort(sorted.begin(), sorted.end());
  int bestB = 0;
  double bestPos = 0;
  for (std::size_t i = 0, j = 0; i < sorted.size(); ++i) {
    while (sorted[i] - sorted[j] > 2 * tol) ++j;
    const int count = static_cast<int>(i - j + 1);
    if (count > bestB) {
      bestB = count;
      bestPos = 0.5 * (sorted[i] + sorted[j]);
    }
  }
  ImageLine lb{r.a.point + bestPos * r.a.direction, dirB};
  r.inliersB = inliersOf(pts, lb, tol, used);
  if (static_cast<int>(r.inliersB.size()) < minPoints || extent(pts, lb, r.inliersB) < minExtentPx)
    return Result<CoarseLinePair>::fail(VisionErrc::OneLine, "only one line of the cross-hairs was found");
  r.b = tlsLine(pts, r.inliersB);
  // Keep b exactly perpendicular to a through its inliers' mean.
  r.b.direction = dirB;
  r.inliersB = inliersOf(pts, r.b, tol, used);
  if (static_cast<int>(r.inliersB.size()) < minPoints)
    return Result<CoarseLinePair>::fail(VisionErrc::OneLine, "only one line of the cross-hairs was found");
  return r;
}

}  // namespace mtp
