#pragma once
// Controller parameters (RunConfig::controller, ControllerParams): per-axis PID gains, lead-lag
// (eq. 6.15), velocity feed-forward, drive saturation, the encoder-aided (friction-threshold) model of
// eq. 6.14, and the Smith predictor on/off (eq. 5.12; takes effect at the next start). Every field
// shows its unit and is limited to a sane range. "Apply" emits the parameters; the runtime applies
// them at its next tick boundary (the safe point). GUI thread.

#include <QWidget>
#include <array>

#include "mtp/runtime/RunConfig.h"

class QDoubleSpinBox;
class QCheckBox;
class QPushButton;
class QLabel;

namespace mtp {

/// Editor of ControllerParams + predictor switch.
class ParametersPanel : public QWidget {
  Q_OBJECT
 public:
  explicit ParametersPanel(QWidget* parent = nullptr);

  void setParams(const ControllerParams& params);
  ControllerParams params() const;
  void setPredictor(bool on);
  bool predictor() const;
  /// Shown after the runtime accepted a change.
  void setStatus(const QString& text);

 signals:
  /// The user pressed Apply (or Enter in a field).
  void applyRequested(const mtp::ControllerParams& params);
  void predictorChanged(bool on);

 private:
  struct AxisFields {
    QDoubleSpinBox* kp = nullptr;
    QDoubleSpinBox* tiS = nullptr;
    QDoubleSpinBox* tdS = nullptr;
    QDoubleSpinBox* derivFilterS = nullptr;
    QDoubleSpinBox* leadS = nullptr;
    QDoubleSpinBox* lagS = nullptr;
    QDoubleSpinBox* feedforward = nullptr;
  };
  QWidget* axisPage(AxisFields& f, const QString& positionUnit);
  static void load(AxisFields& f, const AxisGains& g);
  static AxisGains read(const AxisFields& f, const AxisGains& base);

  std::array<AxisFields, 3> axes_;
  QDoubleSpinBox* saturation_;
  QCheckBox* encoderAided_;
  QCheckBox* predictor_;
  QPushButton* apply_;
  QLabel* status_;
  ControllerParams base_;  ///< fields not shown here (integral reset) are carried through
};

}  // namespace mtp
