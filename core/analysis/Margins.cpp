// Gain/phase margins with an exact delay: adaptive scan + bisection.
#include "mtp/analysis/Margins.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "mtp/analysis/AnalysisErrc.h"
#include "mtp/analysis/PolynomialRoots.h"

namespace mtp {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kWMin = 1e-6, kWMax = 1e7;
// The scan's steps are at most 0.05/T rad/s while the phase crossover is open, so T bounds the
// work: 1000 s keeps it to a few thousand steps. kMaxSteps is the backstop on the loop itself.
constexpr double kMaxDelayS = 1000.0;
constexpr int kMaxSteps = 1000000;

template <typename F>
double bisect(F&& sideOf, double lo, double hi) {
  const bool left = sideOf(lo);
  for (int i = 0; i < 200 && hi - lo > 1e-15 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (sideOf(mid) == left)
      lo = mid;
    else
      hi = mid;
  }
  return 0.5 * (lo + hi);
}

double wrapDeg(double d) {  // (−180, 180]
  d = std::fmod(d, 360.0);
  if (d <= -180.0) d += 360.0;
  if (d > 180.0) d -= 360.0;
  return d;
}

}  // namespace

Result<Margins> computeMargins(const TransferFunction& input) {
  const Result<TransferFunction> v = validated(input);
  if (!v) return v.error();
  const TransferFunction& tf = *v;
  if (!(tf.delayS >= 0 && tf.delayS <= kMaxDelayS)) {
    std::ostringstream os;
    os << "the delay must be in [0, " << kMaxDelayS << "] s, got " << tf.delayS << " s";
    return Error{AnalysisErrc::BadTransferFunction, os.str()};
  }
  const LoopPhase lp(tf);
  auto logMag = [&](double w) { return std::log(std::abs(evaluate(tf, w))); };
  // Branch index of the phase relative to the odd multiples of π: crossings of −180° (mod 360°).
  auto branch = [&](double w) { return std::floor((lp.phase(w) + kPi) / (2.0 * kPi)); };

  Margins m;
  double w = kWMin;
  double lm = logMag(w);
  double br = branch(w);
  bool gcDone = false, pcDone = false;
  for (int steps = 0; w < kWMax && !(gcDone && pcDone); ++steps) {
    if (steps == kMaxSteps) return Error{AnalysisErrc::BadTransferFunction, "the margin scan did not reach 1e7 rad/s"};
    double step = 0.005 * w;  // ≈ 460 points per decade
    if (!pcDone && tf.delayS > 0) step = std::min(step, 0.05 / tf.delayS);
    const double wn = std::min(w + step, kWMax);
    const double lmn = logMag(wn);
    const double brn = branch(wn);
    if (!gcDone && std::isfinite(lm) && std::isfinite(lmn) && (lm > 0) != (lmn > 0)) {
      const double wc = bisect([&](double x) { return logMag(x) > 0; }, w, wn);
      m.gainCrossoverRadS = wc;
      m.phaseMarginDeg = wrapDeg(180.0 + lp.phase(wc) * 180.0 / kPi);
      gcDone = true;
    }
    if (!pcDone && brn != br) {
      const double wp = bisect([&, br](double x) { return branch(x) == br; }, w, wn);
      m.phaseCrossoverRadS = wp;
      m.gainMarginDb = -20.0 * std::log10(std::abs(evaluate(tf, wp)));
      pcDone = true;
    }
    w = wn;
    lm = lmn;
    br = brn;
  }
  return m;
}

}  // namespace mtp
