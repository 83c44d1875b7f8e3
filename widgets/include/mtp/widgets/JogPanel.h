#pragma once
// Jog: press-and-hold buttons per axis move the commanded position in steps while held and stop
// on release (or when the panel loses focus / is disabled); selectable step size. Disabled during
// a run. Emits jogRequested(axis, delta) at kRepeatHz while a button is held. GUI thread.

#include <QWidget>

#include "mtp/runtime/RunSession.h"

class QComboBox;
class QTimer;
class QPushButton;

namespace mtp {

/// ±X, ±Y, ±θ press-and-hold jog with step sizes.
class JogPanel : public QWidget {
  Q_OBJECT
 public:
  static constexpr int kRepeatHz = 20;

  explicit JogPanel(QWidget* parent = nullptr);
  /// Step per repeat: µm for X/Y; θ uses step·1e-4 rad (1 µm ↔ 0.1 mrad).
  double stepUm() const;
  void setStepUm(double um);
  bool isHolding() const;

 signals:
  void jogRequested(mtp::Axis axis, double delta);

 protected:
  void changeEvent(QEvent*) override;

 private:
  void startHold(Axis axis, double sign);
  void stopHold();
  QComboBox* step_;
  QTimer* repeat_;
  Axis axis_ = Axis::X;
  double sign_ = 0;
};

}  // namespace mtp
