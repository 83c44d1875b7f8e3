#include "mtp/widgets/PathPlot.h"

#include <qcustomplot.h>

#include <QTextStream>
#include <algorithm>

namespace mtp {

PathPlot::PathPlot(QWidget* parent) : LivePlot(tr("XY path"), parent) {
  plot_->xAxis->setLabel(tr("x [µm]"));
  plot_->yAxis->setLabel(tr("y [µm]"));
  desired_ = new QCPCurve(plot_->xAxis, plot_->yAxis);
  desired_->setName(tr("desired"));
  desired_->setPen(QPen(QColor(120, 120, 120, 140), 5.0));
  target_ = new QCPCurve(plot_->xAxis, plot_->yAxis);
  target_->setName(tr("target on LCD"));
  target_->setPen(QPen(QColor(230, 140, 0), 1.0));
  target_->setScatterStyle(QCPScatterStyle(QCPScatterStyle::ssCircle, QColor(230, 140, 0), 3));
  actual_ = new QCPCurve(plot_->xAxis, plot_->yAxis);
  actual_->setName(tr("actual"));
  actual_->setPen(QPen(QColor(20, 90, 220), 1.5));
  // The user dragging or zooming stops the auto-range until Clear.
  connect(plot_, &QCustomPlot::mousePress, this, [this] { autoRange_ = false; });
  connect(plot_, &QCustomPlot::mouseWheel, this, [this] { autoRange_ = false; });
}

void PathPlot::setDesiredPath(const std::vector<QPointF>& pathUm) {
  QVector<double> t, x, y;
  t.reserve(int(pathUm.size()));
  x.reserve(int(pathUm.size()));
  y.reserve(int(pathUm.size()));
  for (size_t i = 0; i < pathUm.size(); ++i) {
    t.push_back(double(i));
    x.push_back(pathUm[i].x());
    y.push_back(pathUm[i].y());
  }
  desired_->setData(t, x, y, true);
  autoRange_ = true;
  dirty_ = true;
  refresh();  // idle (no drain replots): the axes show the whole path at once
}

void PathPlot::appendActual(double tS, double xUm, double yUm) {
  if (paused_) return;
  actual_->addData(tS, xUm, yUm);
  latestT_ = std::max(latestT_, tS);
  dirty_ = true;
}

void PathPlot::appendTarget(double tS, double xUm, double yUm) {
  if (paused_) return;
  target_->addData(tS, xUm, yUm);
  latestT_ = std::max(latestT_, tS);
  dirty_ = true;
}

int PathPlot::desiredCount() const { return desired_->data()->size(); }

void PathPlot::clear() {
  actual_->data()->clear();
  target_->data()->clear();
  latestT_ = 0;
  autoRange_ = true;
  dirty_ = true;
}

void PathPlot::refresh() {
  if (paused_ || !dirty_) return;
  dirty_ = false;
  const double from = latestT_ - windowS_;
  actual_->data()->removeBefore(from);
  target_->data()->removeBefore(from);
  if (autoRange_) {
    plot_->rescaleAxes();
    // Equal scales on both axes so the path's shape is true, widening whichever axis has room so
    // that the whole path stays in view (8 % margin).
    const QCPRange xr = plot_->xAxis->range(), yr = plot_->yAxis->range();
    const QRect r = plot_->axisRect()->rect();
    const double w = r.width() > 0 ? r.width() : 1.0, h = r.height() > 0 ? r.height() : 1.0;
    const double perPx = std::max({xr.size() / w, yr.size() / h, 1e-3}) * 1.08;
    plot_->xAxis->setRange(xr.center() - perPx * w / 2, xr.center() + perPx * w / 2);
    plot_->yAxis->setRange(yr.center() - perPx * h / 2, yr.center() + perPx * h / 2);
  }
  plot_->replot(QCustomPlot::rpQueuedReplot);
}

int PathPlot::pointCount() const {
  return desired_->data()->size() + actual_->data()->size() + target_->data()->size();
}

QString PathPlot::visibleCsv() const {
  const QCPRange xr = plot_->xAxis->range(), yr = plot_->yAxis->range();
  QString out;
  QTextStream s(&out);
  s << "series,t_s,x_um,y_um\n";
  auto dump = [&](const QCPCurve* c, const char* name, bool isIndex) {
    for (auto it = c->data()->constBegin(); it != c->data()->constEnd(); ++it) {
      if (!xr.contains(it->key) || !yr.contains(it->value)) continue;
      s << name << ',' << (isIndex ? QString() : QString::number(it->t, 'g', 12)) << ','
        << QString::number(it->key, 'g', 10) << ',' << QString::number(it->value, 'g', 10) << '\n';
    }
  };
  dump(desired_, "desired", true);
  dump(actual_, "actual", false);
  dump(target_, "target", false);
  return out;
}

}  // namespace mtp
