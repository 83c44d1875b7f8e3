#include "mtp/widgets/CameraPanel.h"

#include <QCheckBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QVBoxLayout>

#include "mtp/widgets/HistogramWidget.h"
#include "mtp/widgets/ImageView.h"

namespace mtp {

CameraPanel::CameraPanel(QWidget* parent) : QWidget(parent) {
  setObjectName("cameraPanel");
  view_ = new ImageView(this);
  view_->setObjectName("cameraView");
  histogram_ = new HistogramWidget(this);
  histogram_->setMaximumHeight(80);
  readout_ = new QLabel(tr("u —  v —  I —"), this);
  contrast_ = new QLabel(tr("contrast —"), this);
  contrast_->setObjectName("contrastLabel");
  warning_ = new QLabel(this);
  warning_->setObjectName("saturationWarning");
  warning_->setStyleSheet("QLabel { color: #ff5050; font-weight: bold; }");
  overlayBox_ = new QCheckBox(tr("overlay"), this);
  overlayBox_->setChecked(true);
  connect(overlayBox_, &QCheckBox::toggled, view_, &ImageView::setOverlayVisible);
  connect(view_, &ImageView::pixelHovered, this, [this](int u, int v, int level) {
    readout_->setText(level < 0 ? tr("u %1  v %2  (outside)").arg(u).arg(v)
                                : tr("u %1  v %2  I %3").arg(u).arg(v).arg(level));
  });

  auto* info = new QHBoxLayout;
  info->addWidget(readout_);
  info->addStretch(1);
  info->addWidget(contrast_);
  info->addWidget(warning_);
  info->addWidget(overlayBox_);
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(2, 2, 2, 2);
  layout->addWidget(view_, 1);
  layout->addLayout(info);
  layout->addWidget(histogram_);
  statsClock_.invalidate();
}

void CameraPanel::showFrame(const QImage& frame, const CameraOverlay& overlay) {
  ++framesShown_;
  view_->setImage(frame);
  view_->setOverlay(overlay);
  if (!statsClock_.isValid() || statsClock_.elapsed() >= 1000.0 / kStatsHz) {
    statsClock_.start();
    stats_ = FrameHistogram::of(frame);
    histogram_->setStatistics(stats_);
    contrast_->setText(tr("I %1–%2  contrast %3 %")
                           .arg(stats_.minLevel)
                           .arg(stats_.maxLevel)
                           .arg(stats_.contrastPercent, 0, 'f', 1));
    warning_->setText(stats_.saturated()
                          ? tr("SATURATED %1 %").arg(stats_.saturatedFraction * 100.0, 0, 'f', 2)
                          : QString());
  }
}

void CameraPanel::showMessage(const QString& message) {
  CameraOverlay o;
  o.note = message;
  view_->setOverlay(o);
}

}  // namespace mtp
