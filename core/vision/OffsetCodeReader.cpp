#include "mtp/vision/OffsetCodeReader.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "mtp/geometry/Pose2.h"
#include "mtp/target/TargetErrc.h"
#include "mtp/vision/VisionErrc.h"

namespace mtp {
namespace {

// Bilinear sample of an 8-bit image; NaN outside.
double bilinear(const cv::Mat& img, double u, double v) {
  if (!(u >= 0 && v >= 0 && u <= img.cols - 1 && v <= img.rows - 1)) return std::numeric_limits<double>::quiet_NaN();
  const int u0 = std::min(static_cast<int>(u), img.cols - 2), v0 = std::min(static_cast<int>(v), img.rows - 2);
  const double fu = u - u0, fv = v - v0;
  const uchar* r0 = img.ptr<uchar>(v0);
  const uchar* r1 = img.ptr<uchar>(v0 + 1);
  return (1 - fv) * ((1 - fu) * r0[u0] + fu * r0[u0 + 1]) + fv * ((1 - fu) * r1[u0] + fu * r1[u0 + 1]);
}

}  // namespace

OffsetCodeReader::OffsetCodeReader(const CameraModel& camera, const LcdGeometry& lcd, const OffsetCodeLayout& layout)
    : camera_(camera), lcd_(lcd), layout_(layout) {
  OffsetCodeWord geometry;
  geometry.bits.x.assign(static_cast<std::size_t>(layout.xWordBits + 1), false);
  geometry.bits.y.assign(static_cast<std::size_t>(layout.yWordBits + 1), false);
  cells_ = offsetCodeCells(geometry, layout);
}

Result<OffsetCodeWord> OffsetCodeReader::readPhase(const cv::Mat& img, const PoseEstimate& est, int phase,
                                                   double* startContrast) const {
  const double invMag = est.invMagnification > 0 ? est.invMagnification : camera_.invMagnification;
  const double s = camera_.pixelUm * invMag;  // LCD µm per image px
  const Eigen::Matrix2d rot = rotation(est.thetaRad);
  const double mirror = camera_.mirror ? -1.0 : 1.0;
  const double h = lcd_.pitchHUm, v = lcd_.pitchVUm;
  const double refX = (phase + 0.5) * h / 3.0;  // intersection X within its pixel
  std::vector<double> level(cells_.size());
  for (std::size_t i = 0; i < cells_.size(); ++i) {
    const OffsetCodeCell& c = cells_[i];
    const double cx = c.stripe < 0 ? (c.dx + 0.5) * h : c.dx * h + (c.stripe + 0.5) * h / 3.0;
    const double halfW = (c.stripe < 0 ? h : h / 3.0) * 0.25, halfH = v * 0.25;
    double sum = 0;
    int n = 0;
    for (int a = -1; a <= 1; ++a)
      for (int b = -1; b <= 1; ++b) {
        const Eigen::Vector2d rel(cx - refX + a * halfW, c.dy * v + b * halfH);
        Eigen::Vector2d d = rel / s;
        d.y() *= mirror;
        const Eigen::Vector2d p = Eigen::Vector2d(est.xPx, est.yPx) + rot * d;
        const double val = bilinear(img, p.x(), p.y());
        if (std::isnan(val)) return Error{VisionErrc::CodeNotFound, "offset code lies outside the frame"};
        sum += val;
        ++n;
      }
    level[i] = sum / n;
  }
  double startSum = 0, startMin = 1e9;
  int startN = 0;
  double darkest = 1e9;
  for (std::size_t i = 0; i < cells_.size(); ++i) {
    darkest = std::min(darkest, level[i]);
    if (cells_[i].role == OffsetCodeRole::Start) {
      startSum += level[i];
      startMin = std::min(startMin, level[i]);
      ++startN;
    }
  }
  const double startMean = startN ? startSum / startN : 0;
  const double thr = 0.5 * (startMean + darkest);
  *startContrast = startMean - darkest;
  if (startN == 0 || startMean - darkest < 8.0 || startMin < thr)
    return Error{VisionErrc::CodeNotFound, "offset code start marker not found"};
  OffsetCodeBits bits;
  bits.x.assign(static_cast<std::size_t>(layout_.xWordBits + 1), false);
  bits.y.assign(static_cast<std::size_t>(layout_.yWordBits + 1), false);
  std::vector<std::array<bool, 3>> symX(bits.x.size()), symY(bits.y.size());
  for (std::size_t i = 0; i < cells_.size(); ++i) {
    const OffsetCodeCell& c = cells_[i];
    if (c.role == OffsetCodeRole::Start || c.element < 0 || c.element > 2) continue;
    auto& sym = c.axis == OffsetCodeAxis::X ? symX : symY;
    if (c.bit < 0 || c.bit >= static_cast<int>(sym.size())) continue;
    sym[static_cast<std::size_t>(c.bit)][static_cast<std::size_t>(c.element)] = level[i] > thr;
  }
  for (std::size_t b = 0; b < symX.size(); ++b) {
    const auto bit = decodeOffsetSymbol(symX[b]);
    if (!bit.ok())
      return Error{TargetErrc::InvalidSymbol, "X code symbol " + std::to_string(b) + " is not a valid bit"};
    bits.x[b] = *bit;
  }
  for (std::size_t b = 0; b < symY.size(); ++b) {
    const auto bit = decodeOffsetSymbol(symY[b]);
    if (!bit.ok())
      return Error{TargetErrc::InvalidSymbol, "Y code symbol " + std::to_string(b) + " is not a valid bit"};
    bits.y[b] = *bit;
  }
  return decodeOffsetBits(bits, lcd_, layout_);
}

Result<OffsetCodeWord> OffsetCodeReader::read(const cv::Mat& gray8, const PoseEstimate& estimate,
                                              std::optional<int> stripePhase) const {
  if (gray8.empty() || gray8.type() != CV_8UC1)
    return Error{VisionErrc::BadFormat, "offset code reader needs an 8-bit mono frame"};
  if (stripePhase) {
    double c = 0;
    return readPhase(gray8, estimate, ((*stripePhase % 3) + 3) % 3, &c);
  }
  Result<OffsetCodeWord> best = Error{VisionErrc::CodeNotFound, "offset code start marker not found"};
  double bestContrast = -1;
  for (int phase = 0; phase < 3; ++phase) {
    double c = 0;
    auto r = readPhase(gray8, estimate, phase, &c);
    // Prefer a decoded phase; among equals, the clearest start marker.
    const bool better = (r.ok() && !best.ok()) || (r.ok() == best.ok() && c > bestContrast);
    if (better) {
      best = std::move(r);
      bestContrast = c;
    }
  }
  return best;
}

}  // namespace mtp
