#include "mtp/analysis/Statistics.h"
#include "mtp/analysis/AnalysisErrc.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace mtp {
namespace {

bool allFinite(std::span<const double> x) {
  return std::all_of(x.begin(), x.end(), [](double v) { return std::isfinite(v); });
}

double correlation(std::span<const double> a, std::span<const double> b) {
  const std::size_t n = a.size();
  double ma = 0, mb = 0;
  for (std::size_t i = 0; i < n; ++i) {
    ma += a[i];
    mb += b[i];
  }
  ma /= n;
  mb /= n;
  double sab = 0, saa = 0, sbb = 0;
  for (std::size_t i = 0; i < n; ++i) {
    sab += (a[i] - ma) * (b[i] - mb);
    saa += (a[i] - ma) * (a[i] - ma);
    sbb += (b[i] - mb) * (b[i] - mb);
  }
  return saa > 0 && sbb > 0 ? sab / std::sqrt(saa * sbb) : 0.0;
}

}  // namespace

Result<SampleStatistics> describeSample(std::span<const double> x) {
  if (x.size() < 2) return Result<SampleStatistics>::fail(AnalysisErrc::TooFewSamples, "need at least 2 samples");
  if (!allFinite(x)) return Result<SampleStatistics>::fail(AnalysisErrc::NotFinite, "sample holds NaN or infinity");
  SampleStatistics s;
  s.n = x.size();
  double sum = 0;
  for (double v : x) sum += v;
  s.mean = sum / s.n;
  double ss = 0;
  for (double v : x) ss += (v - s.mean) * (v - s.mean);
  s.stddev = std::sqrt(ss / (s.n - 1));
  s.resolution = 6 * s.stddev;
  const auto [lo, hi] = std::minmax_element(x.begin(), x.end());
  s.min = *lo;
  s.max = *hi;
  return s;
}

double normalQuantile(double p) {
  if (!(p > 0 && p < 1)) return p == 0 ? -INFINITY : (p == 1 ? INFINITY : NAN);
  // Acklam's approximation.
  static const double a[] = {-3.969683028665376e+01, 2.209460984245205e+02,  -2.759285104469687e+02,
                             1.383577518672690e+02,  -3.066479806614716e+01, 2.506628277459239e+00};
  static const double b[] = {-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02,
                             6.680131188771972e+01, -1.328068155288572e+01};
  static const double c[] = {-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                             -2.549732539343734e+00, 4.374664141464968e+00,  2.938163982698783e+00};
  static const double d[] = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00,
                             3.754408661907416e+00};
  const double plow = 0.02425;
  double x;
  if (p < plow) {
    const double q = std::sqrt(-2 * std::log(p));
    x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1);
  } else if (p <= 1 - plow) {
    const double q = p - 0.5, r = q * q;
    x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
        (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1);
  } else {
    const double q = std::sqrt(-2 * std::log(1 - p));
    x = -(((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1);
  }
  // One Halley step on Φ(x) − p.
  const double e = 0.5 * std::erfc(-x / std::numbers::sqrt2) - p;
  const double u = e * std::sqrt(2 * std::numbers::pi) * std::exp(x * x / 2);
  return x - u / (1 + x * u / 2);
}

Result<NormalProbabilityPlot> normalProbabilityPlot(std::span<const double> x) {
  if (x.size() < 3) return Result<NormalProbabilityPlot>::fail(AnalysisErrc::TooFewSamples, "need at least 3 samples");
  if (!allFinite(x))
    return Result<NormalProbabilityPlot>::fail(AnalysisErrc::NotFinite, "sample holds NaN or infinity");
  NormalProbabilityPlot p;
  p.sorted.assign(x.begin(), x.end());
  std::sort(p.sorted.begin(), p.sorted.end());
  if (p.sorted.front() == p.sorted.back())
    return Result<NormalProbabilityPlot>::fail(AnalysisErrc::ConstantSample, "sample has no spread");
  const double n = static_cast<double>(x.size());
  p.z.resize(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) p.z[i] = normalQuantile((i + 1 - 0.375) / (n + 0.25));
  p.correlation = correlation(p.sorted, p.z);
  return p;
}

Result<Regression> linearRegression(std::span<const double> known, std::span<const double> measured) {
  if (known.size() < 2 || known.size() != measured.size())
    return Result<Regression>::fail(AnalysisErrc::TooFewSamples,
                                    "need at least 2 (known, measured) pairs of equal count");
  if (!allFinite(known) || !allFinite(measured))
    return Result<Regression>::fail(AnalysisErrc::NotFinite, "data hold NaN or infinity");
  const std::size_t n = known.size();
  double mk = 0, mm = 0;
  for (std::size_t i = 0; i < n; ++i) {
    mk += known[i];
    mm += measured[i];
  }
  mk /= n;
  mm /= n;
  double skk = 0, skm = 0, s0kk = 0, s0km = 0;
  Regression r;
  for (std::size_t i = 0; i < n; ++i) {
    skk += (known[i] - mk) * (known[i] - mk);
    skm += (known[i] - mk) * (measured[i] - mm);
    s0kk += known[i] * known[i];
    s0km += known[i] * measured[i];
    r.maxDeviation = std::max(r.maxDeviation, std::abs(measured[i] - known[i]));
  }
  if (!(skk > 0)) return Result<Regression>::fail(AnalysisErrc::ConstantSample, "known values have no spread");
  r.slope = skm / skk;
  r.intercept = mm - r.slope * mk;
  r.slopeThroughOrigin = s0km / s0kk;
  r.r = correlation(known, measured);
  return r;
}

}  // namespace mtp
