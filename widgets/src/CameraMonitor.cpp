#include "mtp/widgets/CameraMonitor.h"

#include <QMetaObject>
#include <cmath>

#include "mtp/hw/SimulatedCamera.h"
#include "mtp/target/TargetRasterizer.h"
#include "mtp/vision/CrosshairEstimator.h"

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
    if (p[i] < 0) t0 = std::max(t0, r);
    else t1 = std::min(t1, r);
  }
  if (t0 > t1) return {};
  return {toQ(a + t0 * d), toQ(a + t1 * d)};
}

}  // namespace

struct CameraMonitor::Engine {
  Setup setup;
  SimulatedCamera camera;
  CrosshairEstimator estimator;
  Engine(const Setup& s, const TargetLayout& layout)
      : setup(s), camera(s.camera, s.lcd, layout, RenderSettings{}, 12345),
        estimator(EstimatorConfig{s.camera, s.lcd, layout, {}}) {}
};

CameraMonitor::CameraMonitor(const Setup& setup, const TargetLayout& layout, QObject* parent)
    : QObject(parent), engine_(std::make_unique<Engine>(setup, layout)) {
  worker_ = new QObject;
  worker_->moveToThread(&thread_);
  connect(&thread_, &QThread::finished, worker_, &QObject::deleteLater);
  thread_.setObjectName("camera-monitor");
  thread_.start(QThread::LowPriority);
}

CameraMonitor::~CameraMonitor() {
  thread_.quit();
  thread_.wait();
}

void CameraMonitor::submit(const MonitorScene& scene) {
  {
    std::lock_guard lock(mutex_);
    pending_ = scene;
  }
  if (!scheduled_.exchange(true)) QMetaObject::invokeMethod(worker_, [this] { work(); }, Qt::QueuedConnection);
}

void CameraMonitor::work() {
  // Worker thread.
  std::optional<MonitorScene> scene;
  {
    std::lock_guard lock(mutex_);
    scene.swap(pending_);
  }
  scheduled_ = false;
  if (!scene) return;
  Engine& e = *engine_;
  const Eigen::Vector2d ref0 = targetReferenceUm(e.setup.lcd, e.setup.target.pattern, scene->start);
  const CameraPose pose{scene->truth.theta, ref0.x() + scene->truth.x, ref0.y() + scene->truth.y};
  CameraOverlay overlay;
  QImage image;
  const Status set = e.camera.setScene(scene->shown, pose);
  auto frame = set.ok() ? e.camera.capture(scene->exposureNs) : Result<CameraFrame>(set.error());
  if (!frame) {
    overlay.note = QString::fromStdString(frame.error().message);
  } else {
    const cv::Mat& g = frame->gray;
    image = QImage(g.data, g.cols, g.rows, int(g.step), QImage::Format_Grayscale8).copy();
    EstimateOverlay o;
    auto est = e.estimator.estimate(g, &o);
    if (!est) {
      overlay.note = QStringLiteral("estimator: %1").arg(QString::fromStdString(est.error().message));
    } else {
      overlay.valid = true;
      for (const auto& p : o.points1) overlay.transitionPoints.push_back(toQ(p));
      for (const auto& p : o.points2) overlay.transitionPoints.push_back(toQ(p));
      for (const ImageLine* l : {&o.line1, &o.line2}) {
        const QLineF seg = clipToFrame(*l, g.cols, g.rows);
        if (!seg.isNull()) overlay.fittedLines.push_back(seg);
      }
      for (const auto& d : o.dots) overlay.dots.push_back(toQ(d));
      overlay.intersection = QPointF(est->xPx, est->yPx);
      overlay.hasIntersection = true;
      overlay.xUm = est->xUm;
      overlay.yUm = est->yUm;
      overlay.thetaRad = est->thetaRad;
    }
  }
  ++rendered_;
  emit frameReady(image, overlay);
}

}  // namespace mtp
