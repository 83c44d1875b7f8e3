// Exact frequency response of K·N(s)/D(s)·e^{−sT}.
#include "mtp/analysis/TransferFunction.h"

#include <cmath>
#include <numbers>

#include "mtp/analysis/AnalysisErrc.h"
#include "mtp/analysis/PolynomialRoots.h"

namespace mtp {
namespace {

std::complex<double> polyval(const std::vector<double>& c, std::complex<double> s) {
  std::complex<double> acc = 0.0;
  for (double k : c) acc = acc * s + k;
  return acc;
}

std::vector<double> trimLeading(const std::vector<double>& c) {
  std::size_t i = 0;
  while (i + 1 < c.size() && c[i] == 0.0) ++i;
  return {c.begin() + static_cast<std::ptrdiff_t>(i), c.end()};
}

std::vector<double> polymul(const std::vector<double>& a, const std::vector<double>& b) {
  std::vector<double> r(a.size() + b.size() - 1, 0.0);
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t j = 0; j < b.size(); ++j) r[i + j] += a[i] * b[j];
  return r;
}

}  // namespace

Result<TransferFunction> validated(const TransferFunction& tf) {
  auto bad = [](const std::string& m) { return Result<TransferFunction>::fail(AnalysisErrc::BadTransferFunction, m); };
  if (tf.num.empty()) return bad("numerator has no coefficients");
  if (tf.den.empty()) return bad("denominator has no coefficients");
  for (double c : tf.num)
    if (!std::isfinite(c)) return bad("numerator coefficient is not finite");
  for (double c : tf.den)
    if (!std::isfinite(c)) return bad("denominator coefficient is not finite");
  if (!std::isfinite(tf.gain)) return bad("gain is not finite");
  if (!std::isfinite(tf.delayS) || tf.delayS < 0) return bad("delay must be finite and >= 0");
  TransferFunction out = tf;
  out.num = trimLeading(tf.num);
  out.den = trimLeading(tf.den);
  if (out.den.size() == 1 && out.den[0] == 0.0) return bad("denominator is zero");
  if (out.num.size() == 1 && out.num[0] == 0.0) return bad("numerator is zero");
  if (tf.gain == 0.0) return bad("gain is zero");
  if (out.num.size() > 40 || out.den.size() > 40) return bad("polynomial degree above 39 is not supported");
  return out;
}

std::complex<double> evaluate(const TransferFunction& tf, double omegaRadS) {
  const std::complex<double> s(0.0, omegaRadS);
  return tf.gain * polyval(tf.num, s) / polyval(tf.den, s) * std::exp(-s * tf.delayS);
}

double magnitudeDb(const TransferFunction& tf, double omegaRadS) {
  return 20.0 * std::log10(std::abs(evaluate(tf, omegaRadS)));
}

double continuousPhaseRad(const TransferFunction& tf, double omegaRadS) {
  const LoopPhase lp(tf);
  return lp.phase(omegaRadS);
}

TransferFunction series(const TransferFunction& a, const TransferFunction& b) {
  return {polymul(a.num, b.num), polymul(a.den, b.den), a.gain * b.gain, a.delayS + b.delayS};
}

TransferFunction plantTransferFunction(const MotorParams& m, double outputPerRad) {
  return {{outputPerRad * m.betaRadPerS2PerV}, {1.0, m.alphaPerS, 0.0}, 1.0, 0.0};
}

TransferFunction pidTransferFunction(const PidParams& p) {
  // kp + ki/s + kd·s/(τs + 1) = [(kp·τ + kd)s² + (kp + ki·τ)s + ki] / [τs² + s]
  const double t = p.derivativeFilterTauS;
  return {{p.kp * t + p.kd, p.kp + p.ki * t, p.ki}, {t, 1.0, 0.0}, 1.0, 0.0};
}

TransferFunction leadLagTransferFunction(const LeadLagParams& p) {
  return {{p.leadTimeS, 1.0}, {p.lagTimeS, 1.0}, p.gain, 0.0};
}

// ---- LoopPhase ----

LoopPhase::LoopPhase(const TransferFunction& tf) : tf_(tf) {
  zeros_ = polynomialRoots(tf.num);
  poles_ = polynomialRoots(tf.den);
  const double lead = tf.gain * tf.num.front() / tf.den.front();
  offset_ = lead < 0 ? std::numbers::pi : 0.0;
}

double LoopPhase::phase(double omegaRadS) const {
  const std::complex<double> s(0.0, omegaRadS);
  double ph = offset_ - omegaRadS * tf_.delayS;
  for (const auto& z : zeros_) ph += std::arg(s - z);
  for (const auto& p : poles_) ph -= std::arg(s - p);
  // Snap to the exact argument of L(jω) (root errors only choose the branch).
  const double exact = std::arg(evaluate(tf_, omegaRadS));
  double d = std::remainder(exact - ph, 2.0 * std::numbers::pi);
  return ph + d;
}

}  // namespace mtp
