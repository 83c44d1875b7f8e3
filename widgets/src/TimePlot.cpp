#include "mtp/widgets/TimePlot.h"

#include <qcustomplot.h>

#include <QTextStream>
#include <map>

namespace mtp {

TimePlot::TimePlot(const QString& title, const QString& yUnit, QWidget* parent)
    : LivePlot(title, parent), yUnit_(yUnit) {
  plot_->xAxis->setLabel(tr("t [s]"));
  plot_->yAxis->setLabel(yUnit);
  plot_->axisRect()->insetLayout()->setInsetAlignment(0, Qt::AlignTop | Qt::AlignLeft);
}

int TimePlot::addSeries(const QString& name, const QColor& color, bool dashed) {
  QCPGraph* g = plot_->addGraph();
  g->setName(name);
  QPen pen(color, 1.3);
  if (dashed) pen.setStyle(Qt::DashLine);
  g->setPen(pen);
  graphs_.push_back(g);
  return int(graphs_.size()) - 1;
}

void TimePlot::append(int index, double tS, double value) {
  if (paused_ || index < 0 || index >= int(graphs_.size())) return;
  graphs_[size_t(index)]->addData(tS, value);
  if (tS > latestT_) latestT_ = tS;
  dirty_ = true;
}

void TimePlot::clear() {
  for (QCPGraph* g : graphs_) g->data()->clear();
  latestT_ = 0;
  dirty_ = true;
}

void TimePlot::refresh() {
  if (paused_ || !dirty_) return;
  dirty_ = false;
  const double from = latestT_ - windowS_;
  for (QCPGraph* g : graphs_) g->data()->removeBefore(from);
  plot_->xAxis->setRange(std::max(0.0, from), std::max(latestT_, windowS_ * 0.1));
  bool found = false;
  QCPRange y;
  for (QCPGraph* g : graphs_) {
    bool ok = false;
    const QCPRange r = g->data()->valueRange(ok);
    if (!ok) continue;
    y = found ? QCPRange(std::min(y.lower, r.lower), std::max(y.upper, r.upper)) : r;
    found = true;
  }
  if (found) {
    const double pad = std::max(1e-9, 0.05 * y.size());
    plot_->yAxis->setRange(y.lower - pad, y.upper + pad);
  }
  plot_->replot(QCustomPlot::rpQueuedReplot);
}

int TimePlot::pointCount() const {
  int n = 0;
  for (const QCPGraph* g : graphs_) n += g->data()->size();
  return n;
}

QString TimePlot::visibleCsv() const {
  // One row per distinct time stamp inside the visible x range; empty cells where a series has no sample.
  const QCPRange x = plot_->xAxis->range();
  std::map<double, std::vector<QString>> rows;
  for (size_t i = 0; i < graphs_.size(); ++i) {
    const auto data = graphs_[i]->data();
    for (auto it = data->findBegin(x.lower, false); it != data->constEnd() && it->key <= x.upper; ++it) {
      if (it->key < x.lower) continue;
      auto& row = rows[it->key];
      row.resize(graphs_.size());
      row[i] = QString::number(it->value, 'g', 10);
    }
  }
  QString out;
  QTextStream s(&out);
  s << "t_s";
  for (const QCPGraph* g : graphs_) s << ',' << QString(g->name()).replace(',', ' ') << " [" << yUnit_ << ']';
  s << '\n';
  for (const auto& [t, cells] : rows) {
    s << QString::number(t, 'g', 12);
    for (size_t i = 0; i < graphs_.size(); ++i) s << ',' << (i < cells.size() ? cells[i] : QString());
    s << '\n';
  }
  return out;
}

}  // namespace mtp
