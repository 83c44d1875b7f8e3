#include "mtp/optics/SyntheticCamera.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "mtp/optics/OpticsErrc.h"
#include "mtp/target/TargetRasterizer.h"

namespace mtp {
namespace {

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

/// Fixed per-stripe brightness factor 1 + σ·n, n ≈ N(0, 1) (Irwin–Hall of 4 uniforms from a hash).
double muraFactor(std::uint64_t seed, int col, int row, int k, double sigma) {
  const std::uint64_t h = splitmix64(seed * 0x100000001B3ull ^ (static_cast<std::uint64_t>(col) << 32) ^
                                     (static_cast<std::uint64_t>(row) << 2) ^ static_cast<std::uint64_t>(k));
  const double sum = static_cast<double>((h & 0xFFFF) + ((h >> 16) & 0xFFFF) + ((h >> 32) & 0xFFFF) + (h >> 48));
  const double n = (sum / 65536.0 - 2.0) * std::sqrt(3.0);
  return 1.0 + sigma * n;
}

Status checkSettings(const RenderSettings& s) {
  const bool ok =
      s.supersample >= 1 && s.supersample <= 16 && s.blurGrid >= 1 && std::isfinite(s.psfSigmaPx) &&
      s.psfSigmaPx >= 0 && s.psfSigmaPx <= 50 && std::isfinite(s.gainDn) && s.gainDn >= 0 && std::isfinite(s.blackDn) &&
      std::isfinite(s.readNoiseDn) && s.readNoiseDn >= 0 && std::isfinite(s.shotDnPerE) && s.shotDnPerE >= 0 &&
      s.blackLeak >= 0 && s.blackLeak <= 1 && s.vignetting >= 0 && s.vignetting <= 1 && s.prnu >= 0 && s.prnu < 1 &&
      s.lcdMura >= 0 && s.lcdMura < 1 &&
      std::all_of(s.stripeWeights.begin(), s.stripeWeights.end(), [](double w) { return std::isfinite(w) && w >= 0; });
  if (!ok)
    return Status::fail(OpticsErrc::BadRenderSettings,
                        "render settings out of range (supersample 1…16, σ 0…50 px, non-negative gain, noise, "
                        "weights; leak, vignetting in [0, 1]; prnu, mura in [0, 1))");
  return Ok{};
}

}  // namespace

SyntheticCamera::SyntheticCamera(const CameraModel& camera, const RenderSettings& settings)
    : camera_(camera), settings_(settings) {
  rebuildGainMap();
}

void SyntheticCamera::setSettings(const RenderSettings& settings) {
  settings_ = settings;
  rebuildGainMap();
}

void SyntheticCamera::setCamera(const CameraModel& camera) {
  camera_ = camera;
  rebuildGainMap();
}

void SyntheticCamera::rebuildGainMap() {
  const int w = std::max(camera_.width, 1), h = std::max(camera_.height, 1);
  gainMap_.create(h, w, CV_32F);
  cv::Mat prnu(h, w, CV_32F, cv::Scalar(0));
  if (settings_.prnu > 0) {
    cv::RNG rng(settings_.prnuSeed);
    rng.fill(prnu, cv::RNG::NORMAL, 0.0, 1.0);
  }
  const double cx = (w - 1) / 2.0, cy = (h - 1) / 2.0, rc2 = std::max(cx * cx + cy * cy, 1e-12);
  for (int v = 0; v < h; ++v) {
    float* g = gainMap_.ptr<float>(v);
    const float* p = prnu.ptr<float>(v);
    for (int u = 0; u < w; ++u) {
      const double r2 = ((u - cx) * (u - cx) + (v - cy) * (v - cy)) / rc2;
      g[u] = static_cast<float>(settings_.gainDn * (1.0 - settings_.vignetting * r2) * (1.0 + settings_.prnu * p[u]));
    }
  }
}

CameraPose SyntheticCamera::shotPose(const CameraModel& camera, const LcdGeometry& lcd, const TargetShot& shot) {
  const Eigen::Vector2d ref = targetReferenceUm(lcd, shot.layout.pattern, shot.placement);
  return poseMapping(camera, shot.thetaRad, ref,
                     camera.principalPoint() + Eigen::Vector2d(shot.offsetUPx, shot.offsetVPx));
}

Result<RenderedFrame> SyntheticCamera::renderShot(const LcdGeometry& lcd, const TargetShot& shot, std::uint64_t seed) {
  if (!cacheValid_ || !(cachedLcd_ == lcd) || !(cachedShot_.layout == shot.layout) ||
      !(cachedShot_.placement == shot.placement)) {
    Result<LcdImage> img = rasterizeTarget(lcd, shot.layout, shot.placement);
    if (!img) return img.error();
    cachedImage_ = std::move(img).value();
    cachedLcd_ = lcd;
    cachedShot_ = shot;
    cacheValid_ = true;
  }
  return render(cachedImage_, shotPose(camera_, lcd, shot), seed);
}

Result<RenderedFrame> SyntheticCamera::render(const LcdImage& img, const CameraPose& pose, std::uint64_t seed) {
  if (Status st = checkSettings(settings_); !st) return st.error();
  const LcdGeometry& lcd = img.lcd;
  if (img.rgb.empty() || img.rgb.type() != CV_8UC3 || img.rgb.cols != lcd.columns || img.rgb.rows != lcd.rows ||
      !(lcd.pitchHUm > 0) || !(lcd.pitchVUm > 0))
    return Result<RenderedFrame>::fail(OpticsErrc::BadLcdImage, "LCD image must be CV_8UC3, lcd.columns × lcd.rows");
  if (camera_.width <= 0 || camera_.height <= 0 || !(camera_.umPerPx() > 0) || !std::isfinite(pose.theta) ||
      !std::isfinite(pose.tXUm) || !std::isfinite(pose.tYUm))
    return Result<RenderedFrame>::fail(OpticsErrc::BadRenderSettings, "camera model or pose is not finite/positive");
  if (gainMap_.cols != camera_.width || gainMap_.rows != camera_.height) rebuildGainMap();

  const int W = camera_.width, H = camera_.height, S = settings_.supersample;
  const RenderSettings& st = settings_;
  // Image → LCD: P = A·(u, v) + b (inverse of eq. 4.7); LCD → image: p = F·P + f.
  const Eigen::Vector2d b0 = imageToLcd(camera_, pose, {0.0, 0.0});
  Eigen::Matrix2d A;
  A.col(0) = imageToLcd(camera_, pose, {1.0, 0.0}) - b0;
  A.col(1) = imageToLcd(camera_, pose, {0.0, 1.0}) - b0;
  const Eigen::Matrix2d F = A.inverse();

  const double stripeUm = lcd.stripePitchUm(), rowUm = lcd.pitchVUm;
  const double invStripe = 1.0 / stripeUm, invRow = 1.0 / rowUm;
  const int nStripes = 3 * lcd.columns, nRows = lcd.rows;
  // The footprint is integrated on a grid K× finer than the pixels (K = blurGrid ≤ S), blurred
  // there and binned K×K: the PSF acts before the pixel integration, as in the optics, so narrow
  // lines keep no pixel-phase centroid bias. Each fine cell takes Sf × Sf samples (K·Sf ≥ S).
  const int K = std::clamp(settings_.blurGrid, 1, S), Sf = (S + K - 1) / K;
  std::vector<double> offS, offR;
  for (int j = 0; j < Sf; ++j)
    for (int i = 0; i < Sf; ++i) {
      const Eigen::Vector2d d = A * Eigen::Vector2d(((i + 0.5) / Sf - 0.5) / K, ((j + 0.5) / Sf - 0.5) / K);
      offS.push_back(d.x() * invStripe);
      offR.push_back(d.y() * invRow);
    }
  const double sampleUm = camera_.umPerPx() / (K * Sf);
  const double rampS = std::max(std::min(sampleUm * invStripe, 1.0 - lcd.stripeFill), 1e-9);
  const double rampR = std::max(std::min(sampleUm * invRow, 1.0 - lcd.rowFill), 1e-9);
  const double hwS = lcd.stripeFill / 2, hwR = lcd.rowFill / 2;
  int chan[3];
  for (int k = 0; k < 3; ++k) chan[k] = lcd.order == SubpixelOrder::RGB ? k : 2 - k;
  const double leak = st.blackLeak;
  const double litScale = (1.0 - leak) / 255.0;

  const int FW = W * K, FH = H * K;
  fine_.create(FH, FW, CV_32F);
  fine_.setTo(cv::Scalar(leak));
  // Visible LCD window (cells), with a margin for the footprint and blur.
  const double marginPx = 2.0;
  double minS = 1e300, maxS = -1e300, minR = 1e300, maxR = -1e300;
  for (const auto& c :
       {Eigen::Vector2d(-marginPx, -marginPx), Eigen::Vector2d(W - 1 + marginPx, -marginPx),
        Eigen::Vector2d(-marginPx, H - 1 + marginPx), Eigen::Vector2d(W - 1 + marginPx, H - 1 + marginPx)}) {
    const Eigen::Vector2d p = A * c + b0;
    minS = std::min(minS, p.x() * invStripe), maxS = std::max(maxS, p.x() * invStripe);
    minR = std::min(minR, p.y() * invRow), maxR = std::max(maxR, p.y() * invRow);
  }
  const bool insideLcd = minS >= 0 && minR >= 0 && maxS < nStripes && maxR < nRows;
  const bool windowExists = maxS >= 0 && maxR >= 0 && minS < nStripes && minR < nRows;
  const int c0 = std::clamp(static_cast<int>(std::floor(minS / 3)), 0, lcd.columns - 1);
  const int c1 = std::clamp(static_cast<int>(std::floor(maxS / 3)), 0, lcd.columns - 1);
  const int r0 = std::clamp(static_cast<int>(std::floor(minR)), 0, nRows - 1);
  const int r1 = std::clamp(static_cast<int>(std::floor(maxR)), 0, nRows - 1);
  // Per-frame emission table of the window's stripes: (1 − leak)·weight·mura·level/255.
  const int s0 = 3 * c0, nS = 3 * (c1 - c0 + 1), nR = r1 - r0 + 1;
  table_.assign(windowExists ? static_cast<std::size_t>(nS) * nR : 0, 0.0f);
  long lit = 0;
  if (windowExists)
    for (int r = r0; r <= r1; ++r) {
      const cv::Vec3b* row = img.rgb.ptr<cv::Vec3b>(r);
      float* t = table_.data() + static_cast<std::size_t>(r - r0) * nS;
      for (int c = c0; c <= c1; ++c) {
        const bool any = (row[c][0] | row[c][1] | row[c][2]) != 0;
        lit += any;
        if (!any) continue;
        for (int k = 0; k < 3; ++k) {
          const int level = row[c][chan[k]];
          if (level == 0) continue;
          double e = st.stripeWeights[chan[k]] * level * litScale;
          if (st.lcdMura > 0) e *= muraFactor(st.muraSeed, c, r, k, st.lcdMura);
          t[3 * (c - c0) + k] = static_cast<float>(e);
        }
      }
    }
  // Sample offsets relative to the window origin are added to the pixel's window coordinates.
  const float fHwS = static_cast<float>(hwS), fHwR = static_cast<float>(hwR);
  const float fInvRampS = static_cast<float>(1.0 / rampS), fInvRampR = static_cast<float>(1.0 / rampR);
  const float fNS = windowExists ? static_cast<float>(nS) : 0.0f, fNR = windowExists ? static_cast<float>(nR) : 0.0f;
  std::vector<float> offSf(offS.begin(), offS.end()), offRf(offR.begin(), offR.end());
  const float invCount = 1.0f / static_cast<float>(offS.size());
  const float fLeak = static_cast<float>(leak);

  // Inside the LCD every sample lies in the window (2 px margin ≥ half a footprint): no bounds check.
  // Fine cell (fu, fv) has its centre at pixel coordinates ((fu + 0.5)/K − 0.5, (fv + 0.5)/K − 0.5).
  auto integrate = [&](int fu, int fv) -> float {
    const double u = (fu + 0.5) / K - 0.5, v = (fv + 0.5) / K - 0.5;
    const float ps = static_cast<float>((A(0, 0) * u + A(0, 1) * v + b0.x()) * invStripe - s0);
    const float pr = static_cast<float>((A(1, 0) * u + A(1, 1) * v + b0.y()) * invRow - r0);
    float sum = 0;
    for (std::size_t j = 0; j < offSf.size(); ++j) {
      const float fs = ps + offSf[j], fr = pr + offRf[j];
      if (!insideLcd && !(fs >= 0 && fr >= 0 && fs < fNS && fr < fNR)) continue;  // off the LCD: no light
      const int si = static_cast<int>(fs), ri = static_cast<int>(fr);
      const float t = table_[static_cast<std::size_t>(ri) * nS + si];
      const float cxv = std::clamp((fHwS - std::abs(fs - si - 0.5f)) * fInvRampS + 0.5f, 0.0f, 1.0f);
      const float cyv = std::clamp((fHwR - std::abs(fr - ri - 0.5f)) * fInvRampR + 0.5f, 0.0f, 1.0f);
      sum += fLeak + t * cxv * cyv;
    }
    return sum * invCount;
  };

  const long cells = windowExists ? static_cast<long>(nR) * (c1 - c0 + 1) : 0;
  const bool dense = !insideLcd || lit * 4 > cells;
  int bu0 = W, bu1 = -1, bv0 = H, bv1 = -1;  // bounding box of integrated pixels
  if (dense) {
    for (int fv = 0; fv < FH; ++fv) {
      float* e = fine_.ptr<float>(fv);
      for (int fu = 0; fu < FW; ++fu) e[fu] = integrate(fu, fv);
    }
    bu0 = 0, bu1 = W - 1, bv0 = 0, bv1 = H - 1;
  } else if (lit > 0) {
    mask_.create(H, W, CV_8U);
    mask_.setTo(cv::Scalar(0));
    const double pad = 1.0;  // px: half a rotated footprint plus the edge ramp
    for (int r = r0; r <= r1; ++r) {
      const cv::Vec3b* row = img.rgb.ptr<cv::Vec3b>(r);
      for (int c = c0; c <= c1; ++c) {
        int kmin = 3, kmax = -1;
        for (int k = 0; k < 3; ++k)
          if (row[c][chan[k]] != 0) kmin = std::min(kmin, k), kmax = std::max(kmax, k);
        if (kmax < 0) continue;
        // Lit sub-rectangle of the cell, its image bounding box (+ footprint/ramp pad).
        const double x0 = c * lcd.pitchHUm + kmin * stripeUm, x1 = c * lcd.pitchHUm + (kmax + 1) * stripeUm;
        const double y0 = r * rowUm, y1 = (r + 1) * rowUm;
        const Eigen::Vector2d ctr = F * (Eigen::Vector2d((x0 + x1) / 2, (y0 + y1) / 2) - b0);
        const double hx = 0.5 * (std::abs(F(0, 0)) * (x1 - x0) + std::abs(F(0, 1)) * (y1 - y0)) + pad;
        const double hy = 0.5 * (std::abs(F(1, 0)) * (x1 - x0) + std::abs(F(1, 1)) * (y1 - y0)) + pad;
        const int u0 = std::max(0, static_cast<int>(std::floor(ctr.x() - hx)));
        const int u1 = std::min(W - 1, static_cast<int>(std::ceil(ctr.x() + hx)));
        const int v0 = std::max(0, static_cast<int>(std::floor(ctr.y() - hy)));
        const int v1 = std::min(H - 1, static_cast<int>(std::ceil(ctr.y() + hy)));
        if (u0 > u1 || v0 > v1) continue;
        for (int v = v0; v <= v1; ++v) std::fill_n(mask_.ptr<uchar>(v) + u0, u1 - u0 + 1, uchar{1});
        bu0 = std::min(bu0, u0), bu1 = std::max(bu1, u1), bv0 = std::min(bv0, v0), bv1 = std::max(bv1, v1);
      }
    }
    for (int v = bv0; v <= bv1; ++v) {
      const uchar* m = mask_.ptr<uchar>(v);
      for (int j = 0; j < K; ++j) {
        float* e = fine_.ptr<float>(v * K + j);
        for (int u = bu0; u <= bu1; ++u)
          if (m[u])
            for (int i = 0; i < K; ++i) e[u * K + i] = integrate(u * K + i, v * K + j);
      }
    }
  }
  // Optics blur on the fine grid; outside the integrated box the emission is the constant leak.
  if (st.psfSigmaPx > 0 && bu1 >= bu0) {
    const double sigmaFine = st.psfSigmaPx * K;
    const int rad = std::max(1, static_cast<int>(std::ceil(3.5 * sigmaFine)));
    const cv::Rect roi =
        cv::Rect(bu0 * K - rad, bv0 * K - rad, (bu1 - bu0 + 1) * K + 2 * rad, (bv1 - bv0 + 1) * K + 2 * rad) &
        cv::Rect(0, 0, FW, FH);
    cv::Mat view = fine_(roi);
    cv::GaussianBlur(view, view, cv::Size(2 * rad + 1, 2 * rad + 1), sigmaFine, sigmaFine, cv::BORDER_REPLICATE);
  }
  // Pixel integration: K×K block means of the fine grid.
  if (K == 1)
    fine_.copyTo(emission_);
  else
    cv::resize(fine_, emission_, cv::Size(W, H), 0, 0, cv::INTER_AREA);

  RenderedFrame out;
  out.pose = pose;
  const Eigen::Vector2d ref = lcdToImage(camera_, pose, {img.refXUm, img.refYUm});
  out.xPx = ref.x();
  out.yPx = ref.y();
  const Eigen::Vector2d dir = F.col(0);
  out.thetaRad = camera_.mirror ? wrapPi(std::atan2(dir.y(), dir.x())) : wrapPi(pose.theta);
  out.gray.create(H, W, CV_8U);
  if (st.keepExpected) out.expectedDn.create(H, W, CV_32F);
  const bool noisy = st.readNoiseDn > 0 || st.shotDnPerE > 0;
  if (noisy) {
    noise_.create(H, W, CV_32F);
    cv::RNG rng(seed);
    rng.fill(noise_, cv::RNG::NORMAL, 0.0, 1.0);
  }
  const float black = static_cast<float>(st.blackDn), rn2 = static_cast<float>(st.readNoiseDn * st.readNoiseDn);
  const float shot = static_cast<float>(st.shotDnPerE);
  for (int v = 0; v < H; ++v) {
    const float* e = emission_.ptr<float>(v);
    const float* g = gainMap_.ptr<float>(v);
    const float* n = noisy ? noise_.ptr<float>(v) : nullptr;
    uchar* o = out.gray.ptr<uchar>(v);
    float* x = st.keepExpected ? out.expectedDn.ptr<float>(v) : nullptr;
    for (int u = 0; u < W; ++u) {
      const float signal = std::max(g[u] * e[u], 0.0f);
      float dn = black + signal;
      if (x) x[u] = dn;
      if (n) dn += n[u] * std::sqrt(rn2 + shot * signal);
      o[u] = static_cast<uchar>(std::clamp(std::nearbyint(dn), 0.0f, 255.0f));
    }
  }
  return out;
}

}  // namespace mtp
