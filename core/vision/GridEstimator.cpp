#include "mtp/vision/GridEstimator.h"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <numbers>
#include <opencv2/imgproc.hpp>
#include <string>

#include "EstimatorInternals.h"
#include "mtp/geometry/Pose2.h"
#include "mtp/vision/VisionErrc.h"

namespace mtp {
namespace {

using detail::setPoseSigmas;

constexpr double kPi = std::numbers::pi;
constexpr int kTiles = 4;         // tiles per side for the lattice regression
constexpr int kBins = 128;        // phase bins per period of a fold
constexpr int kOrder = 12;        // Fourier series order fitted to a fold
constexpr int kWeightBins = 64;   // bins of the fold weight tables
constexpr int kMaxPasses = 4;     // fold passes (the first one before the locator)
constexpr double kMaskLo = -0.3;  // locator box (cells (0, 0) … (1, 1) and a margin), cycles
constexpr double kMaskHi = 2.3;
constexpr double kSaturatedFraction = 0.30;  // the lit lattice covers ≈ 36 % of the frame

Result<PoseEstimate> fail(VisionErrc code, std::string message) {
  return Result<PoseEstimate>::fail(code, std::move(message));
}

/// φ(p) = G·(p − p̄) + c: the lattice phases (cycles) of image point p; G's rows are the
/// frequency vectors (cycles/px) of the LCD-X and LCD-Y line families.
struct Lattice {
  Eigen::Matrix2d G = Eigen::Matrix2d::Identity();
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  Eigen::Vector2d pbar = Eigen::Vector2d::Zero();
  Eigen::Vector2d phase(const Eigen::Vector2d& p) const { return G * (p - pbar) + c; }
  Eigen::Vector2d point(const Eigen::Vector2d& phi) const { return pbar + G.inverse() * (phi - c); }
  Eigen::Vector2d point(const Eigen::Vector2d& phi, const Eigen::Matrix2d& Gi) const { return pbar + Gi * (phi - c); }
};

/// A fold's Fourier series (a0 + Σ Re(C_n·e^{2πi·n·φ})) and the symmetric phase offset δ found in it.
struct FoldFit {
  bool ok = false;
  double a0 = 0;
  std::array<std::complex<double>, kOrder + 1> C{};
  double delta = 0;  ///< cycles: the profile is symmetric about φ = δ
  double var = 0;    ///< variance of δ, cycles²
  int harmonics = 0;
  double level(double phi) const {
    double v = a0;
    for (int n = 1; n <= kOrder; ++n) v += std::real(C[n] * std::polar(1.0, 2 * kPi * n * phi));
    return v;
  }
};

/// Fits the series to one fold's bins (weights w, means wi/w at the mean phases wp/w; the bin
/// mean's variance is wv/w², wv = Σ w²·v the pixels' modelled variances) by weighted least squares
/// (weights w²/wv), then δ from the harmonics' phases (n ≡ 0 mod 3 left out when skip3). `sign` is
/// +1 when the lines are brighter than the background (their fundamental is positive at δ).
FoldFit fitFold(const double* w, const double* wi, const double* wp, const double* wv, bool skip3, double sign) {
  FoldFit f;
  constexpr int np = 2 * kOrder + 1;
  Eigen::Matrix<double, np, np> N = Eigen::Matrix<double, np, np>::Zero();
  Eigen::Matrix<double, np, 1> rhs = Eigen::Matrix<double, np, 1>::Zero();
  int nb = 0;
  double sw = 0;
  Eigen::Matrix<double, np, 1> basis;
  auto fillBasis = [&](double phi) {
    basis[0] = 1;
    const std::complex<double> z = std::polar(1.0, 2 * kPi * phi);
    std::complex<double> zn = 1;
    for (int n = 1; n <= kOrder; ++n) {
      zn *= z;
      basis[2 * n - 1] = zn.real();
      basis[2 * n] = zn.imag();
    }
  };
  std::array<double, kBins> ib{};  // 1 / variance of the bin means
  for (int b = 0; b < kBins; ++b) {
    if (!(w[b] > 0) || !(wv[b] > 0)) continue;
    ib[b] = w[b] * w[b] / wv[b];
    ++nb;
    sw += ib[b];
  }
  if (nb < np + 8) return f;
  const double norm = nb / sw;  // keeps the normal matrix O(1) whatever the weights' scale
  for (int b = 0; b < kBins; ++b) {
    if (!(ib[b] > 0)) continue;
    fillBasis(wp[b] / w[b]);
    const double ww = ib[b] * norm, y = wi[b] / w[b];
    N.selfadjointView<Eigen::Lower>().rankUpdate(basis, ww);
    rhs += ww * y * basis;
  }
  N = N.selfadjointView<Eigen::Lower>();
  const Eigen::LDLT<Eigen::Matrix<double, np, np>> ldlt(N);
  if (ldlt.info() != Eigen::Success) return f;
  const Eigen::Matrix<double, np, 1> x = ldlt.solve(rhs);
  if (!x.allFinite()) return f;
  double chi2 = 0;
  for (int b = 0; b < kBins; ++b) {
    if (!(ib[b] > 0)) continue;
    fillBasis(wp[b] / w[b]);
    const double r = wi[b] / w[b] - basis.dot(x);
    chi2 += ib[b] * norm * r * r;
  }
  const double s2 = chi2 / (nb - np);
  const Eigen::Matrix<double, np, np> cov = s2 * ldlt.solve(Eigen::Matrix<double, np, np>::Identity());
  f.a0 = x[0];
  std::array<double, kOrder + 1> omega{};  // 1 / var(arg C_n)
  for (int n = 1; n <= kOrder; ++n) {
    const double al = x[2 * n - 1], be = x[2 * n];
    f.C[n] = {al, -be};
    const double m2 = al * al + be * be;
    if (!(m2 > 0)) continue;
    // (Re C, Im C) = (α, −β): covariance [[Vαα, −Vαβ], [−Vαβ, Vββ]]; arg's variance across C.
    const Eigen::Vector2d uPerp(be / std::sqrt(m2), al / std::sqrt(m2));  // ⊥ to (α, −β)
    Eigen::Matrix2d cz;
    cz << cov(2 * n - 1, 2 * n - 1), -cov(2 * n - 1, 2 * n), -cov(2 * n - 1, 2 * n), cov(2 * n, 2 * n);
    const double va = uPerp.dot(cz * uPerp) / m2;
    if (va > 0 && 1 / va > 4 && !(skip3 && n % 3 == 0)) omega[n] = 1 / va;
  }
  if (omega[1] == 0) return f;
  double delta = -std::arg(sign * f.C[1]) / (2 * kPi);
  double info = 0, chi = 0;
  int used = 0;
  for (int it = 0; it < 6; ++it) {
    const int maxN = it == 0 ? 2 : it == 1 ? 4 : kOrder;
    double num = 0;
    info = 0, chi = 0, used = 0;
    for (int n = 1; n <= maxN; ++n) {
      if (omega[n] == 0) continue;
      double r = std::arg((n == 1 ? sign : 1.0) * f.C[n] * std::polar(1.0, 2 * kPi * n * delta));
      if (n != 1) r -= kPi * std::round(r / kPi);  // a_n may be negative: its phase is 0 or π
      const double k = 2 * kPi * n;
      num += omega[n] * k * r;
      info += omega[n] * k * k;
      chi += omega[n] * r * r;
      ++used;
    }
    delta -= num / info;
  }
  f.harmonics = used;
  if (!std::isfinite(delta)) return f;
  // Maximum likelihood of the symmetric model on the bins themselves (Gauss-Newton from the phase
  // estimate): y_b = a0 + Σ_sym a_n·cos(2πn(φ_b − δ)) + Σ_free (α_n·cos 2πnφ_b + β_n·sin 2πnφ_b),
  // the free harmonics (n ≡ 0 mod 3 along X) carrying no δ. Its covariance is δ's variance.
  std::vector<int> sym, freeN;
  for (int n = 1; n <= kOrder; ++n) (skip3 && n % 3 == 0 ? freeN : sym).push_back(n);
  const int nq = 1 + static_cast<int>(sym.size()) + 2 * static_cast<int>(freeN.size()) + 1;
  Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 2 * kOrder + 2, 1> q =
      Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 2 * kOrder + 2, 1>::Zero(nq);
  q[0] = f.a0;
  for (std::size_t k = 0; k < sym.size(); ++k)
    q[1 + k] = std::real(f.C[sym[k]] * std::polar(1.0, 2 * kPi * sym[k] * delta));
  for (std::size_t k = 0; k < freeN.size(); ++k)
    q[1 + sym.size() + 2 * k] = f.C[freeN[k]].real(), q[2 + sym.size() + 2 * k] = -f.C[freeN[k]].imag();
  q[nq - 1] = delta;
  using Vec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 2 * kOrder + 2, 1>;
  using Mat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 2 * kOrder + 2, 2 * kOrder + 2>;
  Mat JtJ(nq, nq);
  Vec Jtr(nq), j(nq), qv = q;
  std::array<std::complex<double>, kOrder + 1> zs{}, zf{};
  for (int it = 0; it < 4; ++it) {
    JtJ.setZero(), Jtr.setZero();
    const double d = qv[nq - 1];
    for (int b = 0; b < kBins; ++b) {
      if (!(ib[b] > 0)) continue;
      const double phi = wp[b] / w[b];
      const std::complex<double> z = std::polar(1.0, 2 * kPi * (phi - d)), z0 = std::polar(1.0, 2 * kPi * phi);
      zs[0] = zf[0] = 1;
      for (int n = 1; n <= kOrder; ++n) zs[n] = zs[n - 1] * z, zf[n] = zf[n - 1] * z0;
      double model = qv[0], dd = 0;
      j[0] = 1;
      for (std::size_t k = 0; k < sym.size(); ++k) {
        const int n = sym[k];
        j[1 + k] = zs[n].real();
        model += qv[1 + k] * zs[n].real();
        dd += qv[1 + k] * 2 * kPi * n * zs[n].imag();
      }
      for (std::size_t k = 0; k < freeN.size(); ++k) {
        const int n = freeN[k];
        j[1 + sym.size() + 2 * k] = zf[n].real(), j[2 + sym.size() + 2 * k] = zf[n].imag();
        model += qv[1 + sym.size() + 2 * k] * zf[n].real() + qv[2 + sym.size() + 2 * k] * zf[n].imag();
      }
      j[nq - 1] = dd;
      const double r = wi[b] / w[b] - model, ww = ib[b] * norm;
      for (int a = 0; a < nq; ++a) {
        const double wa = ww * j[a];
        Jtr[a] += wa * r;
        for (int c = 0; c <= a; ++c) JtJ(a, c) += wa * j[c];
      }
    }
    JtJ.triangularView<Eigen::StrictlyUpper>() = JtJ.transpose();
    const Eigen::LDLT<Mat> l(JtJ);
    if (l.info() != Eigen::Success) return f;
    const Vec step = l.solve(Jtr);
    if (!step.allFinite() || std::abs(step[nq - 1]) > 0.05) return f;
    qv += step;
  }
  q = qv;
  const Eigen::LDLT<Mat> l(JtJ);
  // The bins' variances are modelled (σ_bg² + κ·level per pixel), so δ's variance is the inverse
  // information itself; χ² also holds the fixed roughness of which pixels land in which bin.
  f.delta = q[nq - 1];
  f.var = norm * l.solve(Vec::Unit(nq, nq - 1))[nq - 1];
  f.ok = std::isfinite(f.delta) && f.var > 0;
  (void)chi;
  return f;
}

/// Tiles' offsets → the lattice correction (Δc at p̄, ΔG row) of one axis, with its covariance.
struct AxisFit {
  bool ok = false;
  Eigen::Vector3d d = Eigen::Vector3d::Zero();
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  int tiles = 0;
  double rmsCycles = 0;
};

AxisFit regress(const std::vector<FoldFit>& fits, const std::vector<Eigen::Vector2d>& centres,
                const Eigen::Vector2d& pbar) {
  AxisFit a;
  int best = -1;
  for (std::size_t t = 0; t < fits.size(); ++t)
    if (fits[t].ok && (best < 0 || fits[t].var < fits[best].var)) best = static_cast<int>(t);
  if (best < 0) return a;
  const double ref = fits[best].delta;
  Eigen::Matrix3d N = Eigen::Matrix3d::Zero();
  Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
  std::vector<std::pair<Eigen::Vector3d, double>> rows;
  std::vector<double> vars;
  for (std::size_t t = 0; t < fits.size(); ++t) {
    if (!fits[t].ok) continue;
    const double d = fits[t].delta - std::round(fits[t].delta - ref);
    const Eigen::Vector2d q = centres[t] - pbar;
    const Eigen::Vector3d h(1, q.x(), q.y());
    N += h * h.transpose() / fits[t].var;
    rhs += h * d / fits[t].var;
    rows.push_back({h, d});
    vars.push_back(fits[t].var);
  }
  a.tiles = static_cast<int>(rows.size());
  if (a.tiles < 4) return a;
  const Eigen::LDLT<Eigen::Matrix3d> ldlt(N);
  a.d = ldlt.solve(rhs);
  double chi2 = 0, ss = 0;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const double r = rows[i].second - rows[i].first.dot(a.d);
    chi2 += r * r / vars[i];
    ss += r * r;
  }
  a.rmsCycles = std::sqrt(ss / rows.size());
  const double scale = std::max(1.0, chi2 / (a.tiles - 3));
  a.cov = scale * ldlt.solve(Eigen::Matrix3d::Identity());
  a.ok = a.d.allFinite() && a.cov.allFinite();
  return a;
}

/// Bilinear level of gray8 at p (inside the frame).
double sampleAt(const cv::Mat& img, const Eigen::Vector2d& p) {
  const int u = std::clamp(static_cast<int>(std::floor(p.x())), 0, img.cols - 2);
  const int v = std::clamp(static_cast<int>(std::floor(p.y())), 0, img.rows - 2);
  const double fu = p.x() - u, fv = p.y() - v;
  const std::uint8_t* r0 = img.ptr<std::uint8_t>(v);
  const std::uint8_t* r1 = img.ptr<std::uint8_t>(v + 1);
  return (1 - fv) * ((1 - fu) * r0[u] + fu * r0[u + 1]) + fv * ((1 - fu) * r1[u] + fu * r1[u + 1]);
}

}  // namespace

GridEstimator::GridEstimator(EstimatorConfig config) : config_(std::move(config)) {}

Result<PoseEstimate> GridEstimator::estimate(const cv::Mat& img, EstimateOverlay* overlay) {
  const EstimatorConfig& cfg = config_;
  const EstimatorOptions& opt = cfg.options;
  if (img.empty() || img.type() != CV_8UC1) return fail(VisionErrc::BadFormat, "expected an 8-bit monochrome frame");
  if (img.cols < std::max(opt.minSidePx, 64) || img.rows < std::max(opt.minSidePx, 64))
    return fail(VisionErrc::TooSmall, "grid frames need at least 64 px per side, got " + std::to_string(img.cols) +
                                          "×" + std::to_string(img.rows));
  if (static_cast<long long>(img.cols) * img.rows > opt.maxPixels)
    return fail(VisionErrc::TooLarge, "frame has more than " + std::to_string(opt.maxPixels) + " pixels");
  if (cfg.layout.pattern != TargetPattern::Grid)
    return fail(VisionErrc::BadLayout, "the grid estimator needs target.pattern \"grid\", the setup has \"" +
                                           toString(cfg.layout.pattern) + "\"");
  const int W = img.cols, H = img.rows;
  const double sign = cfg.layout.polarity == TargetPolarity::WhiteOnBlack ? 1.0 : -1.0;
  const double umPerPxNominal = cfg.camera.umPerPx();
  const double periodUmX = kGridPeriodPixels * cfg.lcd.pitchHUm, periodUmY = kGridPeriodPixels * cfg.lcd.pitchVUm;
  const double tol = opt.magnificationTolerance;

  // Levels: saturation and the background noise (dark quantiles).
  std::array<std::uint32_t, 256> hist{};
  for (int v = 0; v < H; ++v) {
    const std::uint8_t* row = img.ptr<std::uint8_t>(v);
    for (int u = 0; u < W; ++u) ++hist[row[u]];
  }
  const double total = static_cast<double>(W) * H;
  auto quantile = [&](double q) {
    double acc = 0;
    for (int i = 0; i < 256; ++i) {
      acc += hist[i];
      if (acc >= q * total) return static_cast<double>(i);
    }
    return 255.0;
  };
  if (hist[255] > kSaturatedFraction * total)
    return fail(VisionErrc::Saturated,
                std::to_string(100.0 * hist[255] / total) + " % of the pixels are at 255 (at most 30 % for the grid)");
  const double noiseDn =
      std::max(0.5, sign > 0 ? (quantile(0.10) - quantile(0.02)) / 1.48 : (quantile(0.98) - quantile(0.90)) / 1.48);
  // A pixel's modelled variance: σ_bg² + κ·(level − dark), dark the frame's darkest level.
  const double dark = quantile(0.05), var0 = noiseDn * noiseDn, shot = opt.shotNoiseDnPerDn;

  // 1. Coarse lattice from the spectrum of the 2×2-binned, Hann-windowed frame.
  img.convertTo(work_, CV_32F);
  cv::resize(work_, small_, cv::Size(W / 2, H / 2), 0, 0, cv::INTER_AREA);
  const double sx = static_cast<double>(W) / small_.cols, sy = static_cast<double>(H) / small_.rows;
  small_ -= cv::mean(small_)[0];
  if (window_.size() != small_.size()) cv::createHanningWindow(window_, small_.size(), CV_32F);
  small_ = small_.mul(window_);
  const int Wd = cv::getOptimalDFTSize(small_.cols), Hd = cv::getOptimalDFTSize(small_.rows);
  cv::Mat padded;
  cv::copyMakeBorder(small_, padded, 0, Hd - small_.rows, 0, Wd - small_.cols, cv::BORDER_CONSTANT, 0);
  cv::dft(padded, spectrum_, cv::DFT_COMPLEX_OUTPUT);
  auto mag = [&](int kx, int ky) {
    const cv::Vec2f z = spectrum_.at<cv::Vec2f>(((ky % Hd) + Hd) % Hd, ((kx % Wd) + Wd) % Wd);
    return std::hypot(z[0], z[1]);
  };
  // Frequency (cycles per full-frame px) of bin (kx, ky), kx, ky signed.
  auto freq = [&](double kx, double ky) { return Eigen::Vector2d(kx / Wd / sx, ky / Hd / sy); };
  const double fNomX = umPerPxNominal / periodUmX, fNomY = umPerPxNominal / periodUmY;
  const double fLo = std::min(fNomX, fNomY) * (1 - tol), fHi = std::max(fNomX, fNomY) * (1 + tol);
  if (fHi * std::max(sx, sy) > 0.45)
    return fail(VisionErrc::BadSetup, "the grid's period in the image is below 4.5 px: too small to resolve");
  std::vector<double> ring;
  int bx = 0, by = 0;
  double best = -1;
  for (int ky = 0; ky <= Hd / 2; ++ky)
    for (int kx = -Wd / 2; kx < Wd / 2; ++kx) {
      if (ky == 0 && kx <= 0) continue;
      const double f = freq(kx, ky).norm();
      if (f < fLo || f > fHi) continue;
      const double m = mag(kx, ky);
      ring.push_back(m);
      if (m > best) best = m, bx = kx, by = ky;
    }
  if (ring.size() < 16) return fail(VisionErrc::TooSmall, "the frame is too small for the grid's spectrum");
  std::nth_element(ring.begin(), ring.begin() + ring.size() / 2, ring.end());
  const double ringMedian = std::max(ring[ring.size() / 2], 1e-9);
  // Sub-bin peak: parabola through the log magnitudes along each axis.
  auto refine = [&](int kx, int ky) {
    auto vertex = [](double a, double b, double c) {
      const double den = a - 2 * b + c;
      return den < 0 ? std::clamp(0.5 * (a - c) / den, -0.5, 0.5) : 0.0;
    };
    const double l0 = std::log(mag(kx, ky) + 1e-9);
    const double dx = vertex(std::log(mag(kx - 1, ky) + 1e-9), l0, std::log(mag(kx + 1, ky) + 1e-9));
    const double dy = vertex(std::log(mag(kx, ky - 1) + 1e-9), l0, std::log(mag(kx, ky + 1) + 1e-9));
    return freq(kx + dx, ky + dy);
  };
  const Eigen::Vector2d f1 = refine(bx, by);
  const double m1 = best;
  // A lattice's peak is a few bins wide; a single line's spectrum runs on along its direction.
  {
    const Eigen::Vector2d dir = Eigen::Vector2d(bx, by).normalized();
    for (double r : {-4.0, 4.0})
      if (mag(static_cast<int>(std::lround(bx + r * dir.x())), static_cast<int>(std::lround(by + r * dir.y()))) >
          0.3 * m1)
        return fail(VisionErrc::NoTarget, "the spectrum's strongest component is no lattice peak (a line or an edge?)");
  }
  // The other family: the local maximum near f1 turned by 90°.
  const Eigen::Vector2d f2p(-f1.y(), f1.x());
  const int cx2 = static_cast<int>(std::lround(f2p.x() * sx * Wd)),
            cy2 = static_cast<int>(std::lround(f2p.y() * sy * Hd));
  int bx2 = cx2, by2 = cy2;
  double m2 = -1;
  for (int dy = -3; dy <= 3; ++dy)
    for (int dx = -3; dx <= 3; ++dx) {
      const double m = mag(cx2 + dx, cy2 + dy);
      if (m > m2) m2 = m, bx2 = cx2 + dx, by2 = cy2 + dy;
    }
  const Eigen::Vector2d f2 = refine(bx2, by2);
  if (m1 < 12 * ringMedian || m2 < 5 * ringMedian)
    return fail(VisionErrc::NoTarget, "no grid lattice in the spectrum (peaks " + std::to_string(m1 / ringMedian) +
                                          "× and " + std::to_string(m2 / ringMedian) + "× the ring's median)");
  // The rows (LCD Y) carry the stronger fundamental.
  Lattice L;
  L.pbar = Eigen::Vector2d((W - 1) / 2.0, (H - 1) / 2.0);
  const bool firstIsY = m1 >= m2;
  L.G.row(0) = (firstIsY ? f2 : f1).transpose();
  L.G.row(1) = (firstIsY ? f1 : f2).transpose();
  const double amplitudeRatio = std::max(m1, m2) / std::min(m1, m2);
  if (!(std::abs(L.G.determinant()) > 0)) return fail(VisionErrc::NoTarget, "the grid's two line families coincide");

  // 2–4. Fold passes; the locator after the first.
  const int tileCount = kTiles * kTiles;
  const std::size_t foldSize = static_cast<std::size_t>(4) * kBins;
  std::vector<Eigen::Vector2d> centres(tileCount);
  for (int t = 0; t < tileCount; ++t) {
    const int tu = t % kTiles, tv = t / kTiles;
    const double u0 = std::ceil(static_cast<double>(tu) * W / kTiles),
                 u1 = std::ceil(static_cast<double>(tu + 1) * W / kTiles) - 1;
    const double v0 = std::ceil(static_cast<double>(tv) * H / kTiles),
                 v1 = std::ceil(static_cast<double>(tv + 1) * H / kTiles) - 1;
    centres[t] = Eigen::Vector2d((u0 + u1) / 2, (v0 + v1) / 2);
  }
  std::vector<double> wxTable(kWeightBins, 1.0), wyTable(kWeightBins, 1.0);
  std::vector<int> tileOfU(W), tileOfV(H);
  for (int u = 0; u < W; ++u) tileOfU[u] = u * kTiles / W;
  for (int v = 0; v < H; ++v) tileOfV[v] = v * kTiles / H;
  bool located = false;
  AxisFit fitX, fitY;
  FoldFit wholeX, wholeY;
  int passes = 0, locatorCells = 0;
  bool converged = false;
  for (int pass = 0; pass < kMaxPasses && !converged; ++pass) {
    ++passes;
    folds_.assign(foldSize * 2 * tileCount, 0.0);
    // The first pass (coarse lattice, before the locator) takes every second pixel and row.
    const int stride = located ? 1 : 2;
    const Eigen::Vector2d step = stride * L.G.col(0);
    for (int v = 0; v < H; v += stride) {
      const std::uint8_t* row = img.ptr<std::uint8_t>(v);
      Eigen::Vector2d phi = L.phase(Eigen::Vector2d(0, v));
      double* rowFolds = folds_.data() + static_cast<std::size_t>(tileOfV[v]) * kTiles * 2 * foldSize;
      for (int u = 0; u < W; u += stride, phi += step) {
        if (located && phi.x() > kMaskLo && phi.x() < kMaskHi && phi.y() > kMaskLo && phi.y() < kMaskHi) continue;
        const double fx = phi.x() - std::floor(phi.x()), fy = phi.y() - std::floor(phi.y());
        const int bxi = std::min(static_cast<int>(fx * kBins), kBins - 1);
        const int byi = std::min(static_cast<int>(fy * kBins), kBins - 1);
        const double wx = wxTable[std::min(static_cast<int>(fy * kWeightBins), kWeightBins - 1)];
        const double wy = wyTable[std::min(static_cast<int>(fx * kWeightBins), kWeightBins - 1)];
        const double level = row[u];
        double* fX = rowFolds + static_cast<std::size_t>(tileOfU[u]) * 2 * foldSize;
        double* fY = fX + foldSize;
        const double var = var0 + shot * std::max(0.0, level - dark);
        fX[bxi] += wx, fX[kBins + bxi] += wx * level, fX[2 * kBins + bxi] += wx * fx;
        fX[3 * kBins + bxi] += wx * wx * var;
        fY[byi] += wy, fY[kBins + byi] += wy * level, fY[2 * kBins + byi] += wy * fy;
        fY[3 * kBins + byi] += wy * wy * var;
      }
    }
    std::vector<FoldFit> tx(tileCount), ty(tileCount);
    std::vector<double> sumX(foldSize, 0.0), sumY(foldSize, 0.0);
    for (int t = 0; t < tileCount; ++t) {
      const double* fX = folds_.data() + static_cast<std::size_t>(t) * 2 * foldSize;
      const double* fY = fX + foldSize;
      tx[t] = fitFold(fX, fX + kBins, fX + 2 * kBins, fX + 3 * kBins, true, sign);
      ty[t] = fitFold(fY, fY + kBins, fY + 2 * kBins, fY + 3 * kBins, false, sign);
      for (std::size_t i = 0; i < foldSize; ++i) sumX[i] += fX[i], sumY[i] += fY[i];
    }
    wholeX = fitFold(sumX.data(), sumX.data() + kBins, sumX.data() + 2 * kBins, sumX.data() + 3 * kBins, true, sign);
    wholeY = fitFold(sumY.data(), sumY.data() + kBins, sumY.data() + 2 * kBins, sumY.data() + 3 * kBins, false, sign);
    fitX = regress(tx, centres, L.pbar);
    fitY = regress(ty, centres, L.pbar);
    if (!fitX.ok || !fitY.ok || !wholeX.ok || !wholeY.ok)
      return fail(VisionErrc::NoTarget, "the grid's phase fits on fewer than 4 tiles (" + std::to_string(fitX.tiles) +
                                            " along X, " + std::to_string(fitY.tiles) + " along Y)");
    L.c.x() -= fitX.d[0];
    L.c.y() -= fitY.d[0];
    L.G.row(0) -= fitX.d.tail<2>().transpose();
    L.G.row(1) -= fitY.d.tail<2>().transpose();
    const double reach = 0.5 * std::hypot(W, H);
    const double change =
        std::abs(fitX.d[0]) + std::abs(fitY.d[0]) + reach * (fitX.d.tail<2>().norm() + fitY.d.tail<2>().norm());
    // A fold with a lattice off by ε cycles is smeared by ≈ ε/kTiles within a tile (second order in
    // δ); the tiles' regression takes the drift itself.
    if (located && change < 1e-4) converged = true;

    // Weights for the next pass: the modulation one family leaves at the other's phase over the
    // pixel variance there (σ_bg² + κ·(level − dark)).
    {
      double lo = 1e300, hiX = -1e300, loX = 1e300, hiY = -1e300, loY = 1e300;
      std::array<double, kWeightBins> lx{}, ly{};
      for (int b = 0; b < kWeightBins; ++b) {
        const double phi = (b + 0.5) / kWeightBins;
        lx[b] = wholeX.level(phi + wholeX.delta);  // the new lattice's lines sit at φ = 0
        ly[b] = wholeY.level(phi + wholeY.delta);
        loX = std::min(loX, sign * lx[b]), hiX = std::max(hiX, sign * lx[b]);
        loY = std::min(loY, sign * ly[b]), hiY = std::max(hiY, sign * ly[b]);
        lo = std::min({lo, lx[b], ly[b]});
      }
      for (int b = 0; b < kWeightBins; ++b) {
        const double presX = (sign * lx[b] - loX) / std::max(hiX - loX, 1e-9);
        const double presY = (sign * ly[b] - loY) / std::max(hiY - loY, 1e-9);
        const double varX = noiseDn * noiseDn + opt.shotNoiseDnPerDn * std::max(0.0, lx[b] - lo);
        const double varY = noiseDn * noiseDn + opt.shotNoiseDnPerDn * std::max(0.0, ly[b] - lo);
        wyTable[b] = std::max(0.0, 1 - presX) / varX + 1e-6;  // the Y fold, indexed by φx
        wxTable[b] = std::max(0.0, 1 - presY) / varY + 1e-6;  // the X fold, indexed by φy
      }
    }
    if (located) continue;

    // Locator: the cells that stand out from the median cell.
    const Eigen::Matrix2d Gi = L.G.inverse();
    Eigen::Vector2d lo(1e300, 1e300), hi(-1e300, -1e300);
    for (const auto& q :
         {Eigen::Vector2d(0, 0), Eigen::Vector2d(W - 1, 0), Eigen::Vector2d(0, H - 1), Eigen::Vector2d(W - 1, H - 1)}) {
      const Eigen::Vector2d ph = L.phase(q);
      lo = lo.cwiseMin(ph), hi = hi.cwiseMax(ph);
    }
    struct Cell {
      int i, j;
      double d;
    };
    std::vector<Cell> cells;
    auto inside = [&](const Eigen::Vector2d& p) {
      return p.x() >= 1 && p.y() >= 1 && p.x() <= W - 2 && p.y() <= H - 2;
    };
    for (int j = static_cast<int>(std::floor(lo.y())) - 1; j <= static_cast<int>(std::ceil(hi.y())); ++j)
      for (int i = static_cast<int>(std::floor(lo.x())) - 1; i <= static_cast<int>(std::ceil(hi.x())); ++i) {
        if (!inside(L.point({i, j})) || !inside(L.point({i + 1, j})) || !inside(L.point({i, j + 1})) ||
            !inside(L.point({i + 1, j + 1})))
          continue;
        double sum = 0;
        for (int b = -2; b <= 2; ++b)
          for (int a = -2; a <= 2; ++a) sum += sampleAt(img, L.point({i + 0.5 + 0.1 * a, j + 0.5 + 0.1 * b}, Gi));
        cells.push_back({i, j, sum / 25});
      }
    if (cells.size() < 4)
      return fail(VisionErrc::AmbiguousPeriod, "fewer than 4 whole grid cells in the frame: no locator to read");
    std::vector<double> ds;
    for (const Cell& c : cells) ds.push_back(c.d);
    std::nth_element(ds.begin(), ds.begin() + ds.size() / 2, ds.end());
    const double median = ds[ds.size() / 2];
    for (Cell& c : cells) c.d = sign * (c.d - median);
    std::sort(cells.begin(), cells.end(), [](const Cell& a, const Cell& b) { return a.d > b.d; });
    const double contrast = sign * (wholeY.level(wholeY.delta) - wholeY.level(wholeY.delta + 0.5));
    if (!(contrast > 0)) return fail(VisionErrc::NoTarget, "the grid's rows do not stand out from the background");
    int bright = 0;
    while (bright < static_cast<int>(cells.size()) && cells[bright].d > 0.5 * contrast) ++bright;
    if (bright != 3 || (cells.size() > 3 && cells[3].d > 0.3 * contrast))
      return fail(VisionErrc::AmbiguousPeriod,
                  bright == 0 ? "the grid's locator is not in the frame"
                              : std::to_string(bright) + " cells stand out where the locator has 3: period ambiguous");
    // The corner cell neighbours both others along different lattice axes.
    int corner = -1;
    std::array<int, 2> axisSign{0, 0};
    for (int k = 0; k < 3 && corner < 0; ++k) {
      std::array<int, 2> s{0, 0};
      int n = 0;
      for (int m = 0; m < 3; ++m) {
        if (m == k) continue;
        const int di = cells[m].i - cells[k].i, dj = cells[m].j - cells[k].j;
        if (std::abs(di) + std::abs(dj) != 1) break;
        if (di != 0 && s[0] == 0) s[0] = di, ++n;
        if (dj != 0 && s[1] == 0) s[1] = dj, ++n;
      }
      if (n == 2) corner = k, axisSign = s;
    }
    if (corner < 0) return fail(VisionErrc::AmbiguousPeriod, "the 3 cells that stand out do not form the locator's L");
    const Eigen::Vector2d ea = axisSign[0] * Gi.col(0), eb = axisSign[1] * Gi.col(1);
    const double cross = ea.x() * eb.y() - ea.y() * eb.x();
    const bool swapped = (cross > 0) == cfg.camera.mirror;
    if (swapped && amplitudeRatio > 1.5)
      return fail(VisionErrc::AmbiguousPeriod,
                  "the locator's L and the lattice's line widths disagree on which axis is LCD X");
    // New phases: φ' = S·φ − ref, S the axis signs (and swap), ref the corner cell's lower corner.
    Eigen::Matrix2d S = Eigen::Matrix2d::Zero();
    if (!swapped)
      S(0, 0) = axisSign[0], S(1, 1) = axisSign[1];
    else
      S(0, 1) = axisSign[1], S(1, 0) = axisSign[0];
    const Eigen::Vector2d centre = S * Eigen::Vector2d(cells[corner].i + 0.5, cells[corner].j + 0.5);
    L.G = S * L.G;
    L.c = S * L.c - (centre - Eigen::Vector2d(0.5, 0.5));
    located = true;
    locatorCells = 3;
    if (swapped)
      std::fill(wxTable.begin(), wxTable.end(), 1.0), std::fill(wyTable.begin(), wyTable.end(), 1.0);
    else {
      // The tables are indexed by the other axis' phase mod 1; a sign flip mirrors them.
      if (axisSign[1] < 0) std::reverse(wxTable.begin(), wxTable.end());
      if (axisSign[0] < 0) std::reverse(wyTable.begin(), wyTable.end());
    }
  }
  if (!located) return fail(VisionErrc::FitFailed, "the grid's lattice did not settle");
  (void)converged;

  // Pose: the reference intersection φ = (0, 0), θ from both families' directions.
  const bool mirror = cfg.camera.mirror;
  auto poseOf = [&](const Eigen::Matrix2d& G, const Eigen::Vector2d& c) {
    const Eigen::Matrix2d Gi = G.inverse();
    const Eigen::Vector2d p0 = L.pbar - Gi * c;
    const Eigen::Vector2d ex = Gi.col(0), ey = Gi.col(1);
    const double tx = std::atan2(ex.y(), ex.x());
    const double ty = std::atan2(ey.y(), ey.x()) - (mirror ? -kPi / 2 : kPi / 2);
    return Eigen::Vector3d(p0.x(), p0.y(), wrapPi(tx + 0.5 * wrapPi(ty - tx)));
  };
  const Eigen::Vector3d pose = poseOf(L.G, L.c);
  // Covariance: parameters q = (c_x, G_x0, G_x1, c_y, G_y0, G_y1), blocks from the regressions.
  Eigen::Matrix<double, 6, 6> Cq = Eigen::Matrix<double, 6, 6>::Zero();
  Cq.topLeftCorner<3, 3>() = fitX.cov;
  Cq.bottomRightCorner<3, 3>() = fitY.cov;
  Eigen::Matrix<double, 3, 6> J;
  for (int k = 0; k < 6; ++k) {
    const double h = k % 3 == 0 ? 1e-6 : 1e-9;
    Eigen::Matrix2d Gp = L.G, Gm = L.G;
    Eigen::Vector2d cp = L.c, cm = L.c;
    const int r = k / 3, col = k % 3;
    if (col == 0)
      cp[r] += h, cm[r] -= h;
    else
      Gp(r, col - 1) += h, Gm(r, col - 1) -= h;
    Eigen::Vector3d d = poseOf(Gp, cp) - poseOf(Gm, cm);
    d[2] = wrapPi(d[2]);
    J.col(k) = d / (2 * h);
  }
  PoseEstimate pe;
  pe.xPx = pose.x();
  pe.yPx = pose.y();
  pe.thetaRad = pose.z();
  pe.thetaAbsolute = true;
  pe.covPx = J * Cq * J.transpose();
  pe.covPx = 0.5 * (pe.covPx + pe.covPx.transpose()).eval();
  const double umPerPx = 0.5 * (periodUmX * L.G.row(0).norm() + periodUmY * L.G.row(1).norm());
  pe.invMagnification = umPerPx / cfg.camera.pixelUm;
  pe.lcdPitchVUm = cfg.lcd.pitchVUm;
  pe.dotsMeasured = false;
  const double px = 1 / L.G.row(0).norm(), py = 1 / L.G.row(1).norm();
  if (px < periodUmX / umPerPxNominal / (1 + tol) || px > periodUmX / umPerPxNominal / (1 - tol) ||
      py < periodUmY / umPerPxNominal / (1 + tol) || py > periodUmY / umPerPxNominal / (1 - tol))
    return fail(VisionErrc::NoTarget, "the lattice's period is outside the setup's M⁻¹ ± tolerance");
  const Eigen::Vector2d rel =
      rotation(-pe.thetaRad) * (Eigen::Vector2d(pe.xPx, pe.yPx) - cfg.camera.principalPoint()) * umPerPx;
  pe.xUm = rel.x();
  pe.yUm = rel.y();
  setPoseSigmas(pe, cfg.camera.principalPoint(), umPerPx);
  EstimateQuality& q = pe.quality;
  q.pointsLine1 = fitX.tiles;
  q.pointsLine2 = fitY.tiles;
  q.residualRmsPx = std::hypot(fitX.rmsCycles * px, fitY.rmsCycles * py) / std::sqrt(2.0);
  q.newtonIterations = passes;
  q.converged = converged;
  q.dotsFound = locatorCells;
  q.lineWidthPx1 = px;
  q.lineWidthPx2 = py;
  q.contrastDn = sign * (wholeY.level(wholeY.delta) - wholeY.level(wholeY.delta + 0.5));
  q.noiseDn = noiseDn;
  if (overlay) {
    overlay->clear();
    overlay->intersection = Eigen::Vector2d(pe.xPx, pe.yPx);
    const Eigen::Matrix2d Gi = L.G.inverse();
    overlay->line1 = ImageLine{overlay->intersection, Gi.col(0).normalized()};
    overlay->line2 = ImageLine{overlay->intersection, Gi.col(1).normalized()};
  }
  return pe;
}

}  // namespace mtp
