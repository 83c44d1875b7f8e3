#include "mtp/widgets/TargetWindowSink.h"

#include <QMetaObject>
#include <chrono>

#include "mtp/target/TargetRasterizer.h"

namespace mtp {

TargetWindowSink::TargetWindowSink(QObject* parent) : QObject(parent) {
  worker_ = new QObject;
  worker_->moveToThread(&thread_);
  connect(&thread_, &QThread::finished, worker_, &QObject::deleteLater);
  thread_.setObjectName("target-raster");
  thread_.start();
}

TargetWindowSink::~TargetWindowSink() {
  // Before the members go: the raster thread reads them. Deliveries still queued to this object are
  // dropped with it.
  thread_.quit();
  thread_.wait();
}

void TargetWindowSink::setDisplay(const LcdGeometry& lcd, const TargetLayout& layout) {
  std::lock_guard lock(mutex_);
  lcd_ = lcd;
  layout_ = layout;
}

Result<QImage> TargetWindowSink::rasterize(const LcdGeometry& lcd, const TargetLayout& layout,
                                           const TargetPlacement& placement) {
  auto r = rasterizeTarget(lcd, layout, placement);
  if (!r.ok()) return r.error();
  // LcdImage::rgb is R, G, B byte order (QImage::Format_RGB888). The QImage keeps a reference to
  // the Mat's buffer instead of copying 4 MB; the reference is dropped with the last QImage copy.
  auto* keep = new cv::Mat(r->rgb);
  return QImage(
      keep->data, keep->cols, keep->rows, int(keep->step), QImage::Format_RGB888,
      [](void* m) { delete static_cast<cv::Mat*>(m); }, keep);
}

std::int64_t TargetWindowSink::show(const TargetState& state) {
  {
    std::lock_guard lock(mutex_);
    latest_ = state;
  }
  ++received_;
  if (!pending_.exchange(true))
    QMetaObject::invokeMethod(
        worker_, [this] { render(); }, Qt::QueuedConnection);
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

void TargetWindowSink::render() {
  pending_ = false;  // before the copy: a show() from now on schedules another rasterization
  TargetState s;
  LcdGeometry lcd;
  TargetLayout layout;
  {
    std::lock_guard lock(mutex_);
    s = latest_;
    lcd = lcd_;
    layout = layout_;
  }
  auto image = rasterize(lcd, layout, s.placement);
  if (!image.ok()) {
    const QString m = QString::fromStdString(image.error().message);
    QMetaObject::invokeMethod(
        this, [this, m] { emit targetError(m); }, Qt::QueuedConnection);
    return;
  }
  QMetaObject::invokeMethod(
      this,
      [this, s, img = std::move(image).value()] {
        ++delivered_;
        emit targetImageReady(s, img);
      },
      Qt::QueuedConnection);
}

}  // namespace mtp
