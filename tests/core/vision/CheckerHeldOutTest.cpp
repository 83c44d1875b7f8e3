// Method 2 (checker) on held-out frames whose stripe weights are random per frame (issue 18 item 3):
// the corner within RMS 0.03 px and max 0.1 px over the frames reported ok, none of them far off,
// few refused. MTP_CHECKER_N (default 60) sets the set's size, MTP_CHECKER_SEED its seed and
// MTP_CHECKER_VERBOSE=1 prints every frame.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <numbers>

#include "CheckerHeldOut.h"

namespace mtp {
namespace {

int envInt(const char* name, int fallback) {
  const char* e = std::getenv(name);
  return e ? std::atoi(e) : fallback;
}

TEST(CheckerHeldOut, RandomStripeWeightsStayOnTheCorner) {
  const int n = std::max(10, envInt("MTP_CHECKER_N", 60));
  const auto seed = static_cast<std::uint64_t>(envInt("MTP_CHECKER_SEED", 1803));
  const bool verbose = envInt("MTP_CHECKER_VERBOSE", 0) != 0;
  double se = 0, maxE = 0, sm = 0;
  int ok = 0, refused = 0;
  for (int i = 0; i < n; ++i) {
    const testing::CheckerDraw d = testing::drawHeldOutChecker(seed, i);
    ASSERT_TRUE(d.ok);
    auto r = CheckerEstimator(testing::heldOutCheckerConfig(d.polarity)).estimate(d.frame.gray);
    if (!r.ok()) {
      ++refused;
      if (verbose) std::cout << "frame " << i << " refused: " << r.error().name() << " " << r.error().message << "\n";
      continue;
    }
    const double dx = r->xPx - d.frame.xPx, dy = r->yPx - d.frame.yPx, t = d.frame.thetaRad;
    const double ex = std::cos(t) * dx + std::sin(t) * dy, ey = -std::sin(t) * dx + std::cos(t) * dy;
    const double e = std::hypot(dx, dy);
    if (verbose)
      std::cout << "frame " << i << " w " << d.weights[0] << "/" << d.weights[1] << "/" << d.weights[2] << " blur "
                << d.blurPx << " gain " << d.gainDn << (d.polarity == TargetPolarity::BlackOnWhite ? " bow" : "")
                << ": err X " << ex << " Y " << ey << " px, σ " << std::sqrt(r->covPx(0, 0)) << "/"
                << std::sqrt(r->covPx(1, 1)) << "\n";
    EXPECT_LT(e, 0.1) << "frame " << i << " reported ok " << e << " px off";
    se += e * e;
    maxE = std::max(maxE, e);
    sm += std::pow(r->invMagnification / d.invMagnification - 1, 2);
    ++ok;
  }
  ASSERT_GT(ok, 0);
  const double rms = std::sqrt(se / ok), magRms = std::sqrt(sm / ok);
  std::cout << "held-out checkers (seed " << seed << ", random stripe weights): " << ok << " ok, " << refused
            << " refused; rms " << rms << " px, max " << maxE << " px, M^-1 rms " << magRms << "\n";
  EXPECT_LE(rms, 0.03);
  EXPECT_LE(maxE, 0.1);
  EXPECT_LE(refused, n / 20);  // a frame the model cannot explain is refused, but few are
}

}  // namespace
}  // namespace mtp
