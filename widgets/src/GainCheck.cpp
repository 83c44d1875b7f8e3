#include "mtp/widgets/GainCheck.h"

#include <QObject>
#include <cmath>

#include "mtp/analysis/TransferFunction.h"
#include "mtp/control/StateSpace2.h"

namespace mtp {

namespace {

PidParams pidOf(const AxisGains& g) {
  PidParams p;
  p.kp = g.kp;
  p.ki = g.tiS > 0 ? g.kp / g.tiS : 0.0;
  p.kd = g.kp * g.tdS;
  p.derivativeFilterTauS = g.derivFilterS;
  return p;
}

/// LL(s)·PID(s)·Ĝ(s)·e^{−sT}, Ĝ in µm/V.
TransferFunction loopOf(const AxisGains& g, const ArxParams& model, double delayS) {
  TransferFunction l = series(pidTransferFunction(pidOf(g)), plantTransferFunction(motorFromArx(model)));
  if (g.leadS > 0 || g.lagS > 0) l = series(l, leadLagTransferFunction(LeadLagParams{1.0, g.leadS, g.lagS, 0.001}));
  l.delayS = delayS;
  return l;
}

/// Margins of `loop` and its unwrapped phase margin 180° + ∠L(jω_c).
void marginsOf(const TransferFunction& loop, std::optional<Margins>& margins, std::optional<double>& pmDeg) {
  const Result<TransferFunction> tf = validated(loop);
  if (!tf) return;
  const Result<Margins> m = computeMargins(*tf);
  if (!m) return;
  margins = *m;
  if (m->gainCrossoverRadS)
    pmDeg = 180.0 + continuousPhaseRad(*tf, *m->gainCrossoverRadS) * 180.0 / 3.14159265358979323846;
}

QString marginsText(const std::optional<Margins>& m, const std::optional<double>& pmDeg) {
  if (!m) return QObject::tr("not computed");
  QString pm = pmDeg ? QObject::tr("PM %1°").arg(*pmDeg, 0, 'f', 1) : QObject::tr("PM — (no gain crossover)");
  QString gm = QObject::tr("GM ∞");
  if (m->gainMarginDb) {
    gm = QObject::tr("GM %1 dB").arg(*m->gainMarginDb, 0, 'f', 1);
    // A phase crossover below the gain crossover (integral action: the phase starts below −180°)
    // gives the margin for a gain reduction.
    if (m->gainCrossoverRadS && m->phaseCrossoverRadS && *m->phaseCrossoverRadS < *m->gainCrossoverRadS)
      gm += QObject::tr(" (gain reduction)");
  }
  QString wc = m->gainCrossoverRadS ? QObject::tr(" at ω_c %1 rad/s").arg(*m->gainCrossoverRadS, 0, 'f', 1) : QString();
  return pm + wc + QStringLiteral(", ") + gm;
}

/// Gains of `before` → `after` that more than double ("K_p 0.08 → 2 V/µm (×25)").
QStringList doubledGains(const AxisGains& before, const AxisGains& after, const QString& unit) {
  const PidParams b = pidOf(before), a = pidOf(after);
  struct Term {
    const char* name;
    double from, to;
    QString unit;
  };
  const Term terms[] = {{"K_p", b.kp, a.kp, QStringLiteral("V/%1").arg(unit)},
                        {"K_i", b.ki, a.ki, QStringLiteral("V/(%1·s)").arg(unit)},
                        {"K_d", b.kd, a.kd, QStringLiteral("V·s/%1").arg(unit)}};
  QStringList out;
  for (const Term& t : terms) {
    const double from = std::abs(t.from), to = std::abs(t.to);
    if (!(to > 2.0 * from) || to == 0.0) continue;
    const QString ratio = from > 0 ? QObject::tr("×%1").arg(to / from, 0, 'g', 3) : QObject::tr("switched on");
    out << QObject::tr("%1 %2 → %3 %4 (%5)")
               .arg(QString::fromLatin1(t.name))
               .arg(t.from, 0, 'g', 4)
               .arg(t.to, 0, 'g', 4)
               .arg(t.unit, ratio);
  }
  return out;
}

}  // namespace

GainCheck GainCheck::evaluate(const ControllerParams& current, const ControllerParams& proposed, const RunConfig& run) {
  GainCheck c;
  c.predictor_ = run.predictor;
  const double tc = 1.0 / std::max(run.controlHz, 1.0);
  c.delayS_ = run.predictor ? tc : run.latencyS + 0.5 / std::max(run.visionHz, 1e-3) + tc;
  const AxisGains* before[3] = {&current.x, &current.y, &current.theta};
  const AxisGains* after[3] = {&proposed.x, &proposed.y, &proposed.theta};
  const ArxParams* model[2] = {&run.model.x, &run.model.y};
  const char* names[3] = {"X", "Y", "θ"};
  for (int a = 0; a < 3; ++a) {
    Axis ax;
    ax.name = QString::fromUtf8(names[a]);
    ax.doubled = doubledGains(*before[a], *after[a], a < 2 ? QStringLiteral("µm") : QStringLiteral("rad"));
    if (a < 2) {
      ax.modelled = true;
      marginsOf(loopOf(*before[a], *model[a], c.delayS_), ax.before, ax.phaseMarginBeforeDeg);
      marginsOf(loopOf(*after[a], *model[a], c.delayS_), ax.after, ax.phaseMarginAfterDeg);
      // eq. 5.15 on the model at the control period (the predictor's x̂ loop), proportional part.
      const StateSpace2 ss = discretize(PlantModel{PlantModelKind::Arx, *model[a], {}}, tc);
      ax.augmentedAfter = checkAugmentedStability(ss, kLcamUmPerRad, after[a]->kp);
      const AugmentedStability augBefore = checkAugmentedStability(ss, kLcamUmPerRad, before[a]->kp);
      const auto unstable = [](const std::optional<double>& pm) { return pm && *pm <= 0.0; };
      ax.unstableBefore = unstable(ax.phaseMarginBeforeDeg) || (run.predictor && !augBefore.stable);
      ax.unstableAfter = unstable(ax.phaseMarginAfterDeg) || (run.predictor && !ax.augmentedAfter.stable);
    }
    c.axes_.push_back(ax);
  }
  return c;
}

bool GainCheck::unstable() const {
  for (const Axis& a : axes_)
    if (a.unstableAfter) return true;
  return false;
}

bool GainCheck::needsConfirmation() const {
  for (const Axis& a : axes_)
    if ((a.unstableAfter && !a.unstableBefore) || !a.doubled.isEmpty()) return true;
  return false;
}

QString GainCheck::text() const {
  QStringList lines;
  lines << QObject::tr("Loop L = LL·PID·Ĝ·e^(−sT), Ĝ from the profile's model, T = %1 ms (%2):")
               .arg(delayS_ * 1000.0, 0, 'f', 1)
               .arg(predictor_ ? QObject::tr("Smith predictor on: one control period")
                               : QObject::tr("no predictor: latency + ½ vision period + one control period"));
  for (const Axis& a : axes_) {
    if (a.modelled) {
      QString line =
          QObject::tr("%1: %2  →  %3")
              .arg(a.name, marginsText(a.before, a.phaseMarginBeforeDeg), marginsText(a.after, a.phaseMarginAfterDeg));
      if (predictor_) line += QObject::tr("; A_aug ρ = %1").arg(a.augmentedAfter.spectralRadius, 0, 'f', 4);
      if (a.unstableAfter) line += QObject::tr("  — UNSTABLE");
      lines << line;
    } else if (!a.doubled.isEmpty()) {
      lines << QObject::tr("%1: no identified model (margins not computed)").arg(a.name);
    }
    for (const QString& d : a.doubled) lines << QObject::tr("%1: %2 — more than doubled").arg(a.name, d);
  }
  return lines.join('\n');
}

}  // namespace mtp
