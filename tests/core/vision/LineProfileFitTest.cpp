// The matched per-bin line position of Method 1 (detail::MatchedBandProfile) on a known synthetic
// line profile (box of width W ∗ Gaussian σ, sampled at pixel centres, background bg): a known
// offset of the line from the band's centre line is recovered; with read + shot noise its bin
// scatter is smaller than the band centroid's (the Fisher weighting μ'/v); a line on a pixel axis
// (too few sub-pixel phases) is refused so the caller keeps the centroid; the fixed-point single
// precision implementation gives the points of a plain double-precision reference.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/core.hpp>

#include "../../../core/vision/EstimatorInternals.h"
#include "../../../core/vision/MatchedBandProfile.h"

namespace mtp {
namespace {

using namespace detail;

// The reference: the matched bin points written plainly in double precision, two per-pixel
// walks (profile, then per-bin sums), bins by the run's along-line position; MatchedBandProfile
// must give the same points.
struct MatchedScratch {
  std::vector<double> s, n, mu, u, p, mv;
  struct MBin {
    double ea = 0, es = 0, aa = 0, as = 0, ss = 0, pa = 0;
    int count = 0;
    bool clipped = false;
  };
  std::vector<MBin> bins;
};

bool referenceMatchedPoints(const cv::Mat& img, double background, double readVar, double shotDnPerDn,
                            const Eigen::Vector2d& o, const BandLine& L, double binLen, std::vector<BinPoint>& out,
                            MatchedScratch& m) {
  out.clear();
  constexpr double q = 0.125, invQ = 1.0 / q;
  const int K = static_cast<int>(std::ceil(L.h * invQ)) + 2;
  const int nT = 2 * K + 1;
  m.s.assign(nT, 0.0);
  m.n.assign(nT, 0.0);
  double* S = m.s.data();
  double* N = m.n.data();
  forEachBandRun(img, o, L,
                 [&](const std::uint8_t* px, std::ptrdiff_t stride, int n, double d0, double dd, double, bool, int) {
                   double pos = d0 * invQ + K;
                   const double dpos = dd * invQ;
                   for (int r = 0; r < n; ++r, pos += dpos) {
                     const int i = static_cast<int>(pos);
                     const double f = pos - i, v = px[r * stride];
                     S[i] += v - f * v;
                     N[i] += 1 - f;
                     S[i + 1] += f * v;
                     N[i + 1] += f;
                   }
                 });
  // Coverage: every grid node inside |d| ≤ h − 0.5 must have support from both sides' pixels.
  const int inner = static_cast<int>(std::floor((L.h - 0.5) * invQ));
  for (int k = K - inner; k <= K + inner; ++k)
    if (m.n[k] < 2.0) return false;
  // Symmetrised mean profile above the background; nodes without support on either side: none.
  m.mu.assign(nT, std::numeric_limits<double>::quiet_NaN());
  for (int k = 0; k < nT; ++k) {
    const int r = nT - 1 - k;
    const double w = m.n[k] + m.n[r];
    if (m.n[k] < 0.5 || m.n[r] < 0.5) continue;
    m.mu[k] = (m.s[k] + m.s[r]) / w - background;
  }
  // Light smoothing ([1 2 1]/4) against the profile's own noise, then μ' by central differences.
  std::vector<double>& sm = m.s;  // reuse
  for (int k = 0; k < nT; ++k) {
    if (k == 0 || k == nT - 1 || !std::isfinite(m.mu[k - 1]) || !std::isfinite(m.mu[k + 1])) {
      sm[k] = m.mu[k];
      continue;
    }
    sm[k] = 0.25 * (m.mu[k - 1] + 2 * m.mu[k] + m.mu[k + 1]);
  }
  m.mu = sm;
  m.u.assign(nT, 0.0);
  m.p.assign(nT, 0.0);
  m.mv.assign(nT, 0.0);
  constexpr double kUnclipped = 240;
  for (int k = 1; k + 1 < nT; ++k) {
    if (!std::isfinite(m.mu[k - 1]) || !std::isfinite(m.mu[k + 1]) || !std::isfinite(m.mu[k])) continue;
    if (m.mu[k] + background > kUnclipped) continue;  // clipped part of the profile
    const double der = (m.mu[k + 1] - m.mu[k - 1]) * (0.5 * invQ);
    const double var = readVar + shotDnPerDn * std::max(0.0, m.mu[k]);
    m.u[k] = der / var;
    m.p[k] = der * der / var;
    m.mv[k] = m.mu[k] / var;
  }
  for (int k = 0; k < nT; ++k)
    if (!std::isfinite(m.mu[k])) m.mu[k] = 0;
  const int diag = img.cols + img.rows;
  const int off = static_cast<int>(diag / binLen) + 2;
  m.bins.assign(2 * off + 1, MatchedScratch::MBin{});
  const double invBin = 1.0 / binLen;
  const double* MU = m.mu.data();
  const double* U = m.u.data();
  const double* P = m.p.data();
  const double* MV = m.mv.data();
  forEachBandRun(
      img, o, L,
      [&](const std::uint8_t* px, std::ptrdiff_t stride, int n, double d0, double dd, double a, bool clipped, int) {
        const int b = static_cast<int>(std::floor(a * invBin)) + off;
        if (b < 0 || b >= static_cast<int>(m.bins.size())) return;
        double pos = d0 * invQ + K;
        const double dpos = dd * invQ;
        // Per bin the 2×2 normal equations of (amplitude α, shift s); a pixel predicted at the clip
        // level gets no weight.
        auto& B = m.bins[b];
        for (int r = 0; r < n; ++r, pos += dpos) {
          const int i = static_cast<int>(pos);
          const double f = pos - i, g = 1 - f;
          const double mu = g * MU[i] + f * MU[i + 1];
          if (mu >= kUnclipped - background) continue;
          const double u = g * U[i] + f * U[i + 1], mv = g * MV[i] + f * MV[i + 1];
          const double e = px[r * stride] - background - mu;
          B.ea += e * mv;
          B.es += e * u;
          B.aa += mu * mv;
          B.as += mu * u;
          B.ss += g * P[i] + f * P[i + 1];
          B.pa += (g * P[i] + f * P[i + 1]) * a;
        }
        B.count += n;
        B.clipped |= clipped;
      });
  const auto info = [](const MatchedScratch::MBin& B) { return B.aa > 0 ? B.ss - B.as * B.as / B.aa : 0.0; };
  std::vector<double> infos;
  const double expect = 2 * L.h * binLen;
  for (const auto& B : m.bins)
    if (!B.clipped && B.count >= 0.6 * expect && info(B) > 0) infos.push_back(info(B));
  if (infos.empty()) return true;
  std::nth_element(infos.begin(), infos.begin() + infos.size() / 2, infos.end());
  const double med = infos[infos.size() / 2];
  for (const auto& B : m.bins) {
    if (B.clipped || B.count < 0.6 * expect || !(info(B) > 0.25 * med)) continue;
    out.push_back({B.pa / B.ss, (B.as * B.ea - B.aa * B.es) / (B.aa * B.ss - B.as * B.as), info(B)});
  }
  return true;
}

// Line through o + s·n (n = t rotated +90°, t at angle theta), amplitude amp; along the line its
// brightness is 1 + mod·cos(2π·a/period + 0.4), a = t·(p − o) (the LCD's stripes and black matrix).
cv::Mat lineImage(double theta, double s, double amp, double read, double shot, std::uint64_t seed,
                  const Eigen::Vector2d& o, double mod = 0, double period = 1) {
  const double w = 1.8, sigma = 0.8, bg = 12;
  cv::Mat img(200, 160, CV_8UC1);
  cv::RNG rng(seed);
  const Eigen::Vector2d t(std::cos(theta), std::sin(theta)), n(-t.y(), t.x());
  for (int v = 0; v < img.rows; ++v)
    for (int u = 0; u < img.cols; ++u) {
      const double d = n.dot(Eigen::Vector2d(u, v) - o) - s;
      const double g =
          0.5 * (std::erf((d + w / 2) / (std::sqrt(2.0) * sigma)) - std::erf((d - w / 2) / (std::sqrt(2.0) * sigma)));
      const double a = t.dot(Eigen::Vector2d(u, v) - o);
      const double mu = amp * g * (1 + mod * std::cos(2 * 3.141592653589793 * a / period + 0.4));
      const double dn = bg + mu + rng.gaussian(1.0) * std::sqrt(read * read + shot * mu);
      img.at<std::uint8_t>(v, u) = static_cast<std::uint8_t>(std::clamp(std::nearbyint(dn), 0.0, 255.0));
    }
  return img;
}

detail::BandLine band(double theta) {
  const Eigen::Vector2d t(std::cos(theta), std::sin(theta)), n(-t.y(), t.x());
  return {t, n, 0, 3.5, 0};
}

TEST(LineProfileFit, RecoversAKnownOffsetOfANoiselessLine) {
  const double theta = 1.5707963 + 0.013;  // steep line, slowly crossing the pixel phases
  const Eigen::Vector2d o(80.2, 99.6);
  for (double s : {0.0, 0.04, -0.07}) {
    const cv::Mat img = lineImage(theta, s, 200, 0, 0, 1, o);
    std::vector<detail::BinPoint> pts;
    detail::MatchedBandProfile profile;
    ASSERT_TRUE(profile.binPoints(img, 12, 9, 0.25, o, band(theta), 4.0, pts));
    ASSERT_GE(pts.size(), 40u);
    double mean = 0;
    for (const auto& p : pts) mean += p.d;
    mean /= static_cast<double>(pts.size());
    // One Gauss-Newton step from s = 0 with the symmetrised profile (8-bit rounding included).
    EXPECT_NEAR(mean, s, 0.1 * std::abs(s) + 0.003) << "s " << s;
  }
}

TEST(LineProfileFit, AlongLineBrightnessLockedToThePixelPhaseDoesNotShiftTheLine) {
  // Along-line period P = 6.85 px (one LCD pitch) and tan δ = 1/P: each image row sees the line
  // at the same brightness phase as its sub-pixel phase, so one side of the line looks brighter
  // in every bin. The single profile μ(d) reads that as a shift; μ(d)·g(φ) with the period does not.
  const double P = 6.85, theta = 1.5707963267948966 + std::atan(1.0 / P);
  const Eigen::Vector2d o(80.2, 99.6);
  auto meanD = [&](double s, double period) {
    const cv::Mat img = lineImage(theta, s, 150, 0, 0, 1, o, 0.35, P);
    std::vector<detail::BinPoint> pts;
    detail::MatchedBandProfile profile;
    EXPECT_TRUE(profile.binPoints(img, 12, 9, 0.25, o, band(theta), 4.0, pts, 1, period));
    EXPECT_GE(pts.size(), 40u);
    double mean = 0;
    for (const auto& p : pts) mean += p.d;
    return pts.empty() ? 1e9 : mean / static_cast<double>(pts.size());
  };
  for (double s : {0.0, 0.03}) {
    const double plain = meanD(s, 0), modelled = meanD(s, P);
    std::cout << "line at " << s << " px: single profile " << plain << ", with g(phase) " << modelled << "\n";
    EXPECT_GT(std::abs(plain - s), 0.004) << "the pose does not provoke the bias: the test cannot fail";
    EXPECT_NEAR(modelled, s, 0.1 * std::abs(s) + 0.002);
  }
}

TEST(LineProfileFit, ScattersLessThanTheBandCentroidUnderNoise) {
  const double theta = 1.5707963 - 0.021;
  const Eigen::Vector2d o(79.7, 100.3);
  double ssM = 0, ssC = 0;
  long nM = 0, nC = 0;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    const cv::Mat img = lineImage(theta, 0, 180, 3, 0.25, seed, o);
    std::vector<detail::BinPoint> pm, pc;
    detail::MatchedBandProfile profile;
    ASSERT_TRUE(profile.binPoints(img, 12, 9, 0.25, o, band(theta), 4.0, pm));
    std::vector<detail::Bin> bins;
    detail::accumulateIntensityBand(img, 12, o, band(theta), 4.0, bins);
    detail::binPoints(bins, 2 * 3.5 * 4.0, pc);
    for (const auto& p : pm) {
      ssM += p.d * p.d;
      ++nM;
    }
    for (const auto& p : pc) {
      ssC += p.d * p.d;
      ++nC;
    }
  }
  ASSERT_GT(nM, 200);
  ASSERT_GT(nC, 200);
  const double sdM = std::sqrt(ssM / nM), sdC = std::sqrt(ssC / nC);
  std::cout << "bin scatter: matched " << sdM << " px, centroid " << sdC << " px\n";
  EXPECT_LT(sdM, 0.93 * sdC);
}

TEST(LineProfileFit, RefusesALineOnAPixelAxis) {
  const Eigen::Vector2d o(80.3, 100.0);
  const cv::Mat img = lineImage(1.5707963267948966, 0, 200, 0, 0, 1, o);
  std::vector<detail::BinPoint> pts;
  detail::MatchedBandProfile profile;
  EXPECT_FALSE(profile.binPoints(img, 12, 9, 0.25, o, band(1.5707963267948966), 4.0, pts));
  EXPECT_FALSE(profile.binPoints(img, 12, 9, 0.25, o, band(1.5707963267948966), 4.0, pts, 2));
}

TEST(LineProfileFit, RefusesBandsBeyondItsFixedPointGrid) {
  const Eigen::Vector2d o(80.2, 99.6);
  const double theta = 1.5707963 + 0.013;
  const cv::Mat img = lineImage(theta, 0, 200, 0, 0, 1, o);
  const Eigen::Vector2d t(std::cos(theta), std::sin(theta)), n(-t.y(), t.x());
  std::vector<BinPoint> pts;
  MatchedBandProfile profile;
  EXPECT_FALSE(profile.binPoints(img, 12, 9, 0.25, o, BandLine{t, n, 0, 5000, 0}, 4.0, pts));
  EXPECT_FALSE(profile.binPoints(img, 12, 9, 0.25, o, BandLine{t, n, 0, std::nan(""), 0}, 4.0, pts));
  EXPECT_TRUE(pts.empty());
}

TEST(LineProfileFit, AgreesWithThePlainReference) {
  // Any direction (steep and flat walks, both signs of the steps), noise and a line 0.03 px off.
  const Eigen::Vector2d o(80.4, 99.7);
  for (double theta : {1.5707963 + 0.013, 1.5707963 - 0.31, 0.21, -0.52, 2.9}) {
    const Eigen::Vector2d t(std::cos(theta), std::sin(theta)), n(-t.y(), t.x());
    const cv::Mat img = lineImage(theta, 0.03, 180, 3, 0.25, 7, o);
    std::vector<BinPoint> ref, fast, half;
    MatchedScratch scratch;
    MatchedBandProfile profile;
    const BandLine L{t, n, 0, 3.5, 6.0};
    ASSERT_TRUE(referenceMatchedPoints(img, 12, 9, 0.25, o, L, 4.0, ref, scratch));
    ASSERT_TRUE(profile.binPoints(img, 12, 9, 0.25, o, L, 4.0, fast));
    ASSERT_EQ(fast.size(), ref.size()) << "theta " << theta;
    ASSERT_GE(ref.size(), 30u);
    double maxD = 0, maxA = 0, maxW = 0;
    for (std::size_t i = 0; i < ref.size(); ++i) {
      maxD = std::max(maxD, std::abs(fast[i].d - ref[i].d));
      maxA = std::max(maxA, std::abs(fast[i].a - ref[i].a));
      maxW = std::max(maxW, std::abs(fast[i].w / ref[i].w - 1));
    }
    EXPECT_LT(maxD, 1e-4) << "theta " << theta;  // bin scatter is ~0.02 px
    EXPECT_LT(maxA, 1e-3) << "theta " << theta;
    EXPECT_LT(maxW, 5e-4) << "theta " << theta;  // single-precision sums
    // The profile from every 2nd image line: the same points to a fraction of their scatter.
    ASSERT_TRUE(profile.binPoints(img, 12, 9, 0.25, o, L, 4.0, half, 2));
    ASSERT_EQ(half.size(), ref.size());
    double ss = 0;
    for (std::size_t i = 0; i < ref.size(); ++i) ss += std::pow(half[i].d - ref[i].d, 2);
    EXPECT_LT(std::sqrt(ss / static_cast<double>(ref.size())), 0.004) << "theta " << theta;
  }
}

}  // namespace
}  // namespace mtp
