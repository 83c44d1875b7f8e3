// evaluateIso2302(): the ISO 230-2 quantities and their expanded uncertainty (see Iso2302.h).
#include "mtp/analysis/Iso2302.h"
#include "mtp/analysis/AnalysisErrc.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

namespace mtp {
namespace {

Result<Iso2302Result> fail(const std::string& what) {
  return Result<Iso2302Result>::fail(AnalysisErrc::Iso230Input, what);
}

double meanOf(const std::vector<double>& v) {
  return std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

double sdOf(const std::vector<double>& v, double mean) {
  double s = 0;
  for (double x : v) s += (x - mean) * (x - mean);
  return std::sqrt(s / static_cast<double>(v.size() - 1));
}

/// One candidate of a max/min: value, its variance (random part), variance of an s term, position.
struct Term {
  double value;
  double varMean;  // u² of the mean part
  double varS;     // u² of the ±2s part (already × 4), 0 for plain means
  double posUm;
};

/// Range max − min over `terms` with U = 2u (file comment): the extremal terms' variances plus
/// the scale over the distance between their positions.
Iso2302Quantity range(const std::vector<Term>& hi, const std::vector<Term>& lo, double scaleRel) {
  const auto a = std::max_element(hi.begin(), hi.end(), [](const Term& x, const Term& y) { return x.value < y.value; });
  const auto b = std::min_element(lo.begin(), lo.end(), [](const Term& x, const Term& y) { return x.value < y.value; });
  Iso2302Quantity q;
  q.value = a->value - b->value;
  const double scale = scaleRel * (a->posUm - b->posUm);
  q.expandedUm = Iso2302Result::kCoverage * std::sqrt(a->varMean + a->varS + b->varMean + b->varS + scale * scale);
  q.atUm = a->posUm;
  q.toUm = b->posUm;
  return q;
}

/// Largest of per-target values with their variances (repeatability, |reversal|).
Iso2302Quantity largest(const std::vector<Term>& terms) {
  const auto a =
      std::max_element(terms.begin(), terms.end(), [](const Term& x, const Term& y) { return x.value < y.value; });
  Iso2302Quantity q;
  q.value = a->value;
  q.expandedUm = Iso2302Result::kCoverage * std::sqrt(a->varMean + a->varS);
  q.atUm = q.toUm = a->posUm;
  return q;
}

}  // namespace

Result<Iso2302Result> evaluateIso2302(const Iso2302Measurements& d, const Iso2302Instrument& inst) {
  const std::size_t m = d.targetsUm.size();
  if (d.up.size() != m || d.down.size() != m)
    return fail(std::to_string(m) + " targets but " + std::to_string(d.up.size()) + " ↑ and " +
                std::to_string(d.down.size()) + " ↓ series");
  if (m < 2) return fail("at least 2 target positions are needed, got " + std::to_string(m));
  if (!(inst.scaleRel >= 0) || !(inst.deviceUm >= 0) || !std::isfinite(inst.scaleRel) || !std::isfinite(inst.deviceUm))
    return fail("instrument uncertainties must be finite and ≥ 0");
  std::vector<std::size_t> order(m);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return d.targetsUm[a] < d.targetsUm[b]; });
  Iso2302Result r;
  r.repeats = -1;
  const double uDev2 = inst.deviceUm * inst.deviceUm;
  std::vector<Term> upMean, downMean, both, biMean, upHi, upLo, downHi, downLo, allHi, allLo, rUp, rDown, rBi, bAbs;
  double bSum = 0, bVarSum = 0;
  for (std::size_t k = 0; k < m; ++k) {
    const std::size_t i = order[k];
    const double p = d.targetsUm[i];
    const std::string at = "target " + std::to_string(p) + " µm";
    if (!std::isfinite(p)) return fail("target " + std::to_string(i + 1) + " is not a finite number");
    if (k > 0 && p == d.targetsUm[order[k - 1]]) return fail(at + " is given twice");
    const auto& u = d.up[i];
    const auto& w = d.down[i];
    if (u.size() < 2 || w.size() < 2)
      return fail(at + " has " + std::to_string(u.size()) + " ↑ and " + std::to_string(w.size()) +
                  " ↓ approaches; at least 2 in each direction are needed");
    for (const auto* v : {&u, &w})
      for (double x : *v)
        if (!std::isfinite(x)) return fail(at + " has a non-finite deviation");
    Iso2302Target t;
    t.targetUm = p;
    t.nUp = static_cast<int>(u.size());
    t.nDown = static_cast<int>(w.size());
    t.meanUp = meanOf(u);
    t.meanDown = meanOf(w);
    t.mean = 0.5 * (t.meanUp + t.meanDown);
    t.sUp = sdOf(u, t.meanUp);
    t.sDown = sdOf(w, t.meanDown);
    t.reversal = t.meanUp - t.meanDown;
    t.repeatUp = 4 * t.sUp;
    t.repeatDown = 4 * t.sDown;
    const double bi = 2 * t.sUp + 2 * t.sDown + std::abs(t.reversal);
    t.repeat = std::max({bi, t.repeatUp, t.repeatDown});
    r.targets.push_back(t);
    r.repeats = r.repeats < 0 ? std::min(t.nUp, t.nDown) : std::min({r.repeats, t.nUp, t.nDown});

    const double nU = t.nUp, nD = t.nDown;
    const double vMu = t.sUp * t.sUp / nU + uDev2, vMd = t.sDown * t.sDown / nD + uDev2;  // u²(x̄↑), u²(x̄↓)
    const double vSu = t.sUp * t.sUp / (2 * (nU - 1)), vSd = t.sDown * t.sDown / (2 * (nD - 1));  // u²(s)
    const double vB = t.sUp * t.sUp / nU + t.sDown * t.sDown / nD;                                // u²(B_i)
    upMean.push_back({t.meanUp, vMu, 0, p});
    downMean.push_back({t.meanDown, vMd, 0, p});
    both.push_back({t.meanUp, vMu, 0, p});
    both.push_back({t.meanDown, vMd, 0, p});
    biMean.push_back({t.mean, 0.25 * (t.sUp * t.sUp / nU + t.sDown * t.sDown / nD) + uDev2, 0, p});
    upHi.push_back({t.meanUp + 2 * t.sUp, vMu, 4 * vSu, p});
    upLo.push_back({t.meanUp - 2 * t.sUp, vMu, 4 * vSu, p});
    downHi.push_back({t.meanDown + 2 * t.sDown, vMd, 4 * vSd, p});
    downLo.push_back({t.meanDown - 2 * t.sDown, vMd, 4 * vSd, p});
    allHi.push_back(upHi.back());
    allHi.push_back(downHi.back());
    allLo.push_back(upLo.back());
    allLo.push_back(downLo.back());
    rUp.push_back({t.repeatUp, 0, 16 * vSu, p});
    rDown.push_back({t.repeatDown, 0, 16 * vSd, p});
    if (bi >= t.repeatUp && bi >= t.repeatDown)
      rBi.push_back({t.repeat, vB, 4 * vSu + 4 * vSd, p});
    else if (t.repeatUp >= t.repeatDown)
      rBi.push_back({t.repeat, 0, 16 * vSu, p});
    else
      rBi.push_back({t.repeat, 0, 16 * vSd, p});
    bAbs.push_back({std::abs(t.reversal), vB, 0, p});
    bSum += t.reversal;
    bVarSum += vB;
  }
  r.eUp = range(upMean, upMean, inst.scaleRel);
  r.eDown = range(downMean, downMean, inst.scaleRel);
  r.e = range(both, both, inst.scaleRel);
  r.m = range(biMean, biMean, inst.scaleRel);
  r.aUp = range(upHi, upLo, inst.scaleRel);
  r.aDown = range(downHi, downLo, inst.scaleRel);
  r.a = range(allHi, allLo, inst.scaleRel);
  r.rUp = largest(rUp);
  r.rDown = largest(rDown);
  r.r = largest(rBi);
  r.b = largest(bAbs);
  const double md = static_cast<double>(m);
  r.bMean.value = bSum / md;
  r.bMean.expandedUm = Iso2302Result::kCoverage * std::sqrt(bVarSum) / md;
  r.bMean.atUm = r.targets.front().targetUm;
  r.bMean.toUm = r.targets.back().targetUm;
  return r;
}

}  // namespace mtp
