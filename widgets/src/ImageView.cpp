#include "mtp/widgets/ImageView.h"

#include <QMouseEvent>
#include <QPainter>
#include <QWheelEvent>
#include <algorithm>
#include <cmath>

namespace mtp {

ImageView::ImageView(QWidget* parent) : QWidget(parent) {
  setMouseTracking(true);
  setAttribute(Qt::WA_OpaquePaintEvent);
  setMinimumSize(160, 120);
}

void ImageView::setImage(const QImage& image) {
  const bool sizeChanged = image.size() != image_.size();
  image_ = image;
  if (sizeChanged && fitted_) fitToWindow();
  update();
}

void ImageView::setOverlay(const CameraOverlay& overlay) {
  overlay_ = overlay;
  update();
}

void ImageView::setOverlayVisible(bool on) {
  overlayVisible_ = on;
  update();
}

void ImageView::fitToWindow() {
  fitted_ = true;
  if (image_.isNull() || width() <= 0 || height() <= 0) return;
  zoom_ = std::min(double(width()) / image_.width(), double(height()) / image_.height());
  // Centre the image.
  origin_ = QPointF((image_.width() - width() / zoom_) / 2.0, (image_.height() - height() / zoom_) / 2.0);
  update();
}

void ImageView::centerOn(QPointF imagePx, double zoom) {
  zoom_ = std::clamp(zoom, 0.05, 64.0);
  fitted_ = false;
  origin_ = imagePx + QPointF(0.5, 0.5) - QPointF(width(), height()) / (2.0 * zoom_);
  update();
}

void ImageView::setZoom(double zoom, QPointF anchorWidget) {
  zoom = std::clamp(zoom, 0.05, 64.0);
  // Keep the image point under the anchor fixed. origin_ is in edge coordinates (centre − 0.5).
  const QPointF edge = origin_ + anchorWidget / zoom_;
  zoom_ = zoom;
  origin_ = edge - anchorWidget / zoom_;
  fitted_ = false;
  update();
}

QPointF ImageView::toImage(QPointF widgetPos) const { return origin_ + widgetPos / zoom_ - QPointF(0.5, 0.5); }

QPointF ImageView::toWidget(QPointF imagePos) const { return (imagePos + QPointF(0.5, 0.5) - origin_) * zoom_; }

void ImageView::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.fillRect(rect(), QColor(40, 40, 40));
  if (image_.isNull()) {
    p.setPen(Qt::lightGray);
    p.drawText(rect(), Qt::AlignCenter, tr("no image"));
    return;
  }
  p.setRenderHint(QPainter::SmoothPixmapTransform, false);
  const QRectF target(toWidget(QPointF(-0.5, -0.5)), QSizeF(image_.width() * zoom_, image_.height() * zoom_));
  p.drawImage(target, image_);
  if (overlayVisible_) paintOverlay(p);
}

void ImageView::paintOverlay(QPainter& p) const {
  if (!overlay_.valid && overlay_.note.isEmpty()) return;
  p.setRenderHint(QPainter::Antialiasing, true);
  const auto& o = overlay_;
  p.setPen(QPen(QColor(0, 200, 255), 1));
  for (const QPointF& t : o.transitionPoints) {
    const QPointF w = toWidget(t);
    p.drawLine(w - QPointF(2, 0), w + QPointF(2, 0));
    p.drawLine(w - QPointF(0, 2), w + QPointF(0, 2));
  }
  p.setPen(QPen(QColor(255, 220, 0), 1.5));
  for (const QLineF& l : o.fittedLines) p.drawLine(QLineF(toWidget(l.p1()), toWidget(l.p2())));
  p.setPen(QPen(QColor(80, 255, 80), 1.5));
  for (const QPointF& d : o.dots) p.drawEllipse(toWidget(d), 5, 5);
  if (o.hasIntersection) {
    p.setPen(QPen(QColor(255, 60, 60), 2));
    const QPointF c = toWidget(o.intersection);
    p.drawEllipse(c, 7, 7);
  }
  p.setRenderHint(QPainter::Antialiasing, false);
  const QStringList lines = overlayText(o);
  int width = 0;
  for (const QString& l : lines) width = std::max(width, p.fontMetrics().horizontalAdvance(l));
  const QString text = lines.join(QLatin1Char('\n'));
  const QRect box(6, 6, width + 12, p.fontMetrics().lineSpacing() * int(lines.size()) + 6);
  p.fillRect(box, QColor(0, 0, 0, 170));
  p.setPen(o.valid ? Qt::white : QColor(255, 120, 120));
  p.drawText(box, Qt::AlignLeft | Qt::AlignVCenter, text);
}

QStringList ImageView::overlayText(const CameraOverlay& o) {
  if (!o.valid) return {o.note};
  // Each coordinate names its frame: the intersection in image pixels (camera frame, u right, v
  // down) and the estimate x̄ = target − principal point in µm, stage frame (the runtime's H_m maps
  // stage axes onto LCD axes unrotated, α = 0).
  QStringList lines;
  if (o.hasIntersection)
    lines << QStringLiteral("camera frame  u %1 px  v %2 px")
                 .arg(o.intersection.x(), 0, 'f', 2)
                 .arg(o.intersection.y(), 0, 'f', 2);
  lines << QStringLiteral("stage frame  x̄ %1 µm  ȳ %2 µm  θ %3 mrad")
               .arg(o.xUm, 0, 'f', 2)
               .arg(o.yUm, 0, 'f', 2)
               .arg(o.thetaRad * 1e3, 0, 'f', 3);
  return lines;
}

void ImageView::wheelEvent(QWheelEvent* e) {
  const double steps = e->angleDelta().y() / 120.0;
  setZoom(zoom_ * std::pow(1.25, steps), e->position());
  userMoved_ = true;
  e->accept();
}

void ImageView::mousePressEvent(QMouseEvent* e) {
  if (e->button() == Qt::LeftButton) {
    dragging_ = true;
    dragStart_ = e->pos();
    dragOrigin_ = origin_;
  }
}

void ImageView::mouseMoveEvent(QMouseEvent* e) {
  if (dragging_) {
    origin_ = dragOrigin_ - QPointF(e->pos() - dragStart_) / zoom_;
    fitted_ = false;
    userMoved_ = true;
    update();
  }
  const QPointF ip = toImage(e->position());
  const int u = int(std::lround(ip.x())), v = int(std::lround(ip.y()));
  int level = -1;
  if (!image_.isNull() && image_.valid(u, v)) level = qGray(image_.pixel(u, v));
  emit pixelHovered(u, v, level);
}

void ImageView::mouseReleaseEvent(QMouseEvent*) { dragging_ = false; }

void ImageView::mouseDoubleClickEvent(QMouseEvent*) {
  userMoved_ = false;
  fitToWindow();
}

void ImageView::resizeEvent(QResizeEvent*) {
  if (fitted_) fitToWindow();
}

}  // namespace mtp
