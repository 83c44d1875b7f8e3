#include "mtp/widgets/CameraPanel.h"

#include <QCheckBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QVBoxLayout>

#include <cmath>

#include "mtp/runtime/LiveFrame.h"
#include "mtp/widgets/HistogramWidget.h"
#include "mtp/widgets/ImageView.h"

namespace mtp {

namespace {

QPointF toQ(const Eigen::Vector2d& p) { return {p.x(), p.y()}; }

/// The segment of `line` inside the w × h frame (px), or an empty line when it misses the frame.
QLineF clipToFrame(const ImageLine& line, int w, int h) {
  const double reach = std::hypot(double(w), double(h));
  const Eigen::Vector2d a = line.point - reach * line.direction, b = line.point + reach * line.direction;
  // Liang–Barsky against [-0.5, w-0.5] × [-0.5, h-0.5].
  double t0 = 0, t1 = 1;
  const Eigen::Vector2d d = b - a;
  const double p[4] = {-d.x(), d.x(), -d.y(), d.y()};
  const double q[4] = {a.x() + 0.5, w - 0.5 - a.x(), a.y() + 0.5, h - 0.5 - a.y()};
  for (int i = 0; i < 4; ++i) {
    if (p[i] == 0) {
      if (q[i] < 0) return {};
      continue;
    }
    const double r = q[i] / p[i];
    if (p[i] < 0)
      t0 = std::max(t0, r);
    else
      t1 = std::min(t1, r);
  }
  if (t0 > t1) return {};
  return {toQ(a + t0 * d), toQ(a + t1 * d)};
}

}  // namespace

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

  overlayBox_ = new QCheckBox(tr("overlay"), this);
  overlayBox_->setChecked(true);
  connect(overlayBox_, &QCheckBox::toggled, view_, &ImageView::setOverlayVisible);
  connect(view_, &ImageView::pixelHovered, this, [this](int u, int v, int level) {
    readout_->setText(level < 0 ? tr("u %1  v %2  (outside)").arg(u).arg(v)
                                : tr("u %1  v %2  I %3").arg(u).arg(v).arg(level));
  });

  // Two rows (pixel readout | levels and exposure) so that the dock stays narrow at 1280 px.
  auto* info = new QHBoxLayout;
  info->addWidget(readout_);
  info->addStretch(1);
  info->addWidget(overlayBox_);
  auto* levels = new QHBoxLayout;
  levels->addWidget(contrast_);
  levels->addStretch(1);
  levels->addWidget(warning_);
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(2, 2, 2, 2);
  layout->addWidget(view_, 1);
  layout->addLayout(info);
  layout->addLayout(levels);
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
    contrast_->setText(
        tr("I %1–%2  contrast %3 %").arg(stats_.minLevel).arg(stats_.maxLevel).arg(stats_.contrastPercent, 0, 'f', 1));
    // The camera & target check's threshold and words (exposureVerdict): red only when it would
    // say "saturated".
    const bool bad = stats_.exposure() != "ok";
    warning_->setText(tr("exposure %1 (%2 % ≥ %3 DN)")
                          .arg(QString::fromStdString(stats_.exposure()))
                          .arg(stats_.saturatedFraction * 100.0, 0, 'f', 2)
                          .arg(kSaturatedLevelDn));
    warning_->setStyleSheet(bad ? "QLabel { color: #ff5050; font-weight: bold; }" : "QLabel { color: palette(text); }");
  }
}

CameraOverlay CameraPanel::overlayOf(const LiveFrame& f) {
  CameraOverlay overlay;
  if (!f.estimated) {
    overlay.note = QString::fromStdString(f.error);
    return overlay;
  }
  const EstimateOverlay& o = f.overlay;
  overlay.valid = true;
  overlay.transitionPoints.reserve(o.points1.size() + o.points2.size());
  for (const auto& p : o.points1) overlay.transitionPoints.push_back(toQ(p));
  for (const auto& p : o.points2) overlay.transitionPoints.push_back(toQ(p));
  for (const ImageLine* l : {&o.line1, &o.line2}) {
    const QLineF seg = clipToFrame(*l, f.gray.cols, f.gray.rows);
    if (!seg.isNull()) overlay.fittedLines.push_back(seg);
  }
  for (const auto& d : o.dots) overlay.dots.push_back(toQ(d));
  overlay.intersection = QPointF(f.estimate.xPx, f.estimate.yPx);
  overlay.hasIntersection = true;
  overlay.xUm = f.estimate.xUm;
  overlay.yUm = f.estimate.yUm;
  overlay.thetaRad = f.estimate.thetaRad;
  if (!f.error.empty()) overlay.note = QString::fromStdString(f.error);  // e.g. offset-code failure
  return overlay;
}

void CameraPanel::showLiveFrame(const LiveFrame& f) {
  lastSequence_ = f.sequence;
  if (f.gray.empty() || f.gray.type() != CV_8UC1) {
    showMessage(QString::fromStdString(f.error.empty() ? std::string("no frame") : f.error));
    return;
  }
  const cv::Mat& g = f.gray;
  showFrame(QImage(g.data, g.cols, g.rows, int(g.step), QImage::Format_Grayscale8).copy(), overlayOf(f));
}

void CameraPanel::showMessage(const QString& message) {
  CameraOverlay o;
  o.note = message;
  view_->setOverlay(o);
}

}  // namespace mtp
