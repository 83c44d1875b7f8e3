#pragma once
// The check shown before controller gains are applied (Parameters → Apply): for X and Y, the gain
// and phase margins of the loop L(s) = LL(s)·PID(s)·Ĝ(s)·e^{−sT} with the profile's identified
// model Ĝ (the run's PredictorModel: ARX → β/(s² + αs) by eq. 5.9, times L_CAM µm/rad, eq. 5.11),
// before and after the change (analysis/Margins: exact delay), and the Smith predictor's
// model-loop eigenvalue check A_aug of eq. 5.14-5.15 with the new K_p (control/AugmentedStability).
// The delay T: with the predictor, the controller sees the undelayed model output (eq. 5.12), so T
// is one control period (½ for the zero-order hold, ½ for the tick between measure and drive);
// without it, T = latency + ½ vision period (the held measurement) + one control period.
// The phase margin shown is 180° + the continuous (unwrapped) phase ∠L(jω_c) at the lowest gain
// crossover — Margins wraps it to (−180°, 180°], which hides a delay's lag of more than a turn.
// A loop is called unstable when that phase margin is ≤ 0 or, with
// the predictor, A_aug has an eigenvalue on or outside the unit circle. The parallel gains that
// act (K_p, K_i = K_p/T_i, K_d = K_p·T_d) are compared per axis; confirmation is needed when a loop
// becomes unstable or a gain more than doubles (a term switched on from 0 counts as more than
// doubling). θ has no identified model in the profile: only its gains are compared.

#include <QString>
#include <QStringList>
#include <optional>
#include <vector>

#include "mtp/analysis/Margins.h"
#include "mtp/control/AugmentedStability.h"
#include "mtp/runtime/RunConfig.h"

namespace mtp {

/// Margins and gain changes of a proposed controller change (see the file comment).
class GainCheck {
 public:
  /// One axis: the loop before and after (X and Y), and its gains that more than double.
  struct Axis {
    QString name;                   ///< "X", "Y", "θ"
    bool modelled = false;          ///< margins computed (X, Y)
    std::optional<Margins> before;  ///< empty when not modelled or refused
    std::optional<Margins> after;
    std::optional<double> phaseMarginBeforeDeg;  ///< unwrapped, see the file comment
    std::optional<double> phaseMarginAfterDeg;
    AugmentedStability augmentedAfter;
    bool unstableBefore = false;
    bool unstableAfter = false;
    QStringList doubled;  ///< "K_p 0.08 → 2 V/µm (×25)"
  };

  /// `current` is what the loop uses now, `proposed` the change; `run` gives Ĝ, the rates, the
  /// latency and whether the predictor is on.
  static GainCheck evaluate(const ControllerParams& current, const ControllerParams& proposed, const RunConfig& run);

  const std::vector<Axis>& axes() const { return axes_; }
  double delayS() const { return delayS_; }
  /// True when a loop becomes unstable (was stable, or was not computed) or a gain more than doubles.
  bool needsConfirmation() const;
  /// True when a loop is unstable with the proposed gains.
  bool unstable() const;
  /// Margins before → after per axis and the gains that more than double, one line each.
  QString text() const;

 private:
  std::vector<Axis> axes_;
  double delayS_ = 0;
  bool predictor_ = true;
};

}  // namespace mtp
