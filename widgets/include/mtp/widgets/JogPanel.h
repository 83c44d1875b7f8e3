#pragma once
// Jog controls (GUI thread; the motion itself is JogDriver's ramped profile):
//   ±X, ±Y, ±θ buttons: with step "continuous", press and hold to move at the jog speed, release
//   to brake to a stop; with a step size, each press moves one ramped step (θ: the step in
//   mrad/10, i.e. 1 µm ↔ 0.1 mrad).
//   Keys while the panel has the focus (click it): ← → X−/X+, ↓ ↑ Y−/Y+, PgDn/PgUp θ−/θ+, held
//   like the buttons (auto-repeat ignored, also where the platform does not flag it: a release
//   followed by a press of the same key within kReleaseDebounceMs is not a release); Space stops
//   every axis (ramped).
//   Speed: jog speed in µm/s (X, Y) and mrad/s (θ).
//   Go to: an absolute position (stage frame, relative to the run's start) in µm / mrad.
// Disabled while a run moves; disabling ends a hold (holdReleased for the held axis).

#include <QWidget>

#include "mtp/geometry/Pose2.h"
#include "mtp/runtime/RunSession.h"

class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QTimer;

namespace mtp {

/// Jog buttons, keys, speed and "go to".
class JogPanel : public QWidget {
  Q_OBJECT
 public:
  static constexpr int kReleaseDebounceMs = 60;

  explicit JogPanel(QWidget* parent = nullptr);
  /// Step per press, µm (θ: step·1e-4 rad); 0 = continuous (press and hold).
  double stepUm() const;
  void setStepUm(double um);
  /// Jog speeds: X / Y in µm/s, θ in mrad/s.
  double speedUmS() const;
  double thetaSpeedMradS() const;
  void setSpeeds(double umS, double mradS);
  /// The "go to" fields (µm, µm, rad).
  Pose2 goToTarget() const;
  void setGoToTarget(const Pose2& target);
  /// An axis is held (continuous mode, button or key down).
  bool isHolding() const { return held_; }
  /// Line under the controls (the driver's last message, the commanded position).
  void setStatus(const QString& text);
  /// The keys as documented (Help → Keyboard shortcuts).
  static QString keyHelp();

 signals:
  /// Continuous mode: an axis button or key went down (sign ±1) / up.
  void holdPressed(mtp::Axis axis, int sign);
  void holdReleased(mtp::Axis axis);
  /// Step mode: one step of `delta` (µm, rad for θ).
  void stepRequested(mtp::Axis axis, double delta);
  void goToRequested(const mtp::Pose2& target);
  void stopRequested();
  void speedsChanged(double umS, double mradS);

 protected:
  void changeEvent(QEvent* e) override;
  void keyPressEvent(QKeyEvent* e) override;
  void keyReleaseEvent(QKeyEvent* e) override;

 private:
  void press(Axis axis, int sign);
  void release();
  QComboBox* step_;
  QDoubleSpinBox* speed_;
  QDoubleSpinBox* thetaSpeed_;
  QDoubleSpinBox* goX_;
  QDoubleSpinBox* goY_;
  QDoubleSpinBox* goTheta_;
  QLabel* status_;
  QTimer* releaseDelay_;
  int heldKey_ = 0;  ///< key holding the axis (0 = a button or none)
  bool held_ = false;
  Axis heldAxis_ = Axis::X;
};

}  // namespace mtp
