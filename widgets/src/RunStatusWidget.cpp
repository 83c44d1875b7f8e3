#include "mtp/widgets/RunStatusWidget.h"

#include <QHBoxLayout>
#include <QLabel>

namespace mtp {

RunStatusWidget::RunStatusWidget(QWidget* parent) : QWidget(parent) {
  auto* layout = new QHBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->setSpacing(14);
  auto make = [&](const char* name, const QString& tip) {
    auto* l = new QLabel(this);
    l->setObjectName(name);
    l->setToolTip(tip);
    layout->addWidget(l);
    return l;
  };
  state_ = make("runStateLabel", tr("run state"));
  control_ = make("controlRateLabel", tr("measured control rate f_c and tick lateness (median / max)"));
  camera_ = make("cameraFpsLabel", tr("frames captured per second"));
  vision_ = make("visionRateLabel", tr("vision feedback rate f_V.B."));
  ratio_ = make("ratioLabel", tr("f_T.P./f_V.B. (eq. 6.12: keep below 1)"));
  calibration_ = make("calibrationLabel", tr("active calibration"));
  mode_ = make("modeBadge", tr("synthetic camera, or a hardware one"));
  stageMode_ = make("stageBadge", tr("simulated XYθ stage, or a StageLink drive"));
  setCameraMode(false);
  setStageMode(false);
  setCalibration(tr("default profile"));
  showProgress(RunProgress{});
}

namespace {

void paintBadge(QLabel* l, const QString& what, bool hardware, const QString& detail) {
  l->setText(QStringLiteral(" %1 %2 ").arg(what, hardware ? QObject::tr("HARDWARE") : QObject::tr("SIMULATION")));
  l->setStyleSheet(hardware ? "QLabel { background: #1f7a1f; color: white; font-weight: bold; }"
                            : "QLabel { background: #d98c00; color: black; font-weight: bold; }");
  if (!detail.isEmpty()) l->setToolTip(detail);
}

}  // namespace

void RunStatusWidget::setCameraMode(bool hardware, const QString& detail) {
  cameraHardware_ = hardware;
  paintBadge(mode_, tr("CAMERA"), hardware, detail);
}

void RunStatusWidget::setStageMode(bool hardware, const QString& detail) {
  stageHardware_ = hardware;
  paintBadge(stageMode_, tr("STAGE"), hardware, detail);
}

void RunStatusWidget::setCalibration(const QString& text) { calibration_->setText(tr("cal: %1").arg(text)); }

void RunStatusWidget::setEStopLatched(bool latched) {
  eStopLatched_ = latched;
  showProgress(last_);
}

void RunStatusWidget::setHoldRun(bool hold) {
  holdRun_ = hold;
  showProgress(last_);
}

void RunStatusWidget::showProgress(const RunProgress& p) {
  last_ = p;
  if (eStopLatched_) {
    state_->setText(tr("E-STOP LATCHED (%1)").arg(QString::fromStdString(toString(p.state))));
    state_->setStyleSheet("QLabel { background: #c00000; color: white; font-weight: bold; }");
  } else if (holdRun_ && p.state == RunState::Paused) {
    state_->setText(tr("state: hold (jog)"));
    state_->setStyleSheet(QString());
  } else {
    state_->setText(tr("state: %1").arg(QString::fromStdString(toString(p.state))));
    state_->setStyleSheet(QString());
  }
  control_->setText(tr("f_c %1 Hz  jitter %2 / %3 µs")
                        .arg(p.controlRateHz, 0, 'f', 0)
                        .arg(p.jitterMedianUs, 0, 'f', 0)
                        .arg(p.jitterMaxUs, 0, 'f', 0));
  camera_->setText(tr("camera %1 fps").arg(p.cameraFps, 0, 'f', 1));
  vision_->setText(tr("f_V.B. %1 Hz").arg(p.fVbHz, 0, 'f', 1));
  ratio_->setText(p.fVbHz > 0 ? tr("f_T.P./f_V.B. %1").arg(p.fTpHz / p.fVbHz, 0, 'f', 2) : tr("f_T.P./f_V.B. —"));
}

QString RunStatusWidget::text() const {
  return QStringList{mode_->text().trimmed(), stageMode_->text().trimmed(),
                     state_->text(),          control_->text(),
                     camera_->text(),         vision_->text(),
                     ratio_->text(),          calibration_->text()}
      .join("  |  ");
}

}  // namespace mtp
