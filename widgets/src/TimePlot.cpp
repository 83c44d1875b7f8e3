#include "mtp/widgets/TimePlot.h"

#include <qcustomplot.h>

#include <QComboBox>
#include <QTextStream>
#include <algorithm>
#include <cmath>
#include <map>

namespace mtp {

TimePlot::TimePlot(const QString& title, const QString& yUnit, QWidget* parent)
    : LivePlot(title, parent), yUnit_(yUnit) {
  plot_->xAxis->setLabel(tr("t [s]"));
  plot_->yAxis->setLabel(yUnit);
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

int TimePlot::addView(const QString& name, const QString& yLabel, const std::vector<int>& series) {
  views_.push_back({name, yLabel, series});
  const int index = int(views_.size()) - 1;
  if (views_.size() == 2) {
    viewBox_ = new QComboBox(this);
    viewBox_->setObjectName("plotView");
    viewBox_->setToolTip(tr("Which quantity the plot shows (its axis names it)"));
    viewBox_->setSizeAdjustPolicy(QComboBox::AdjustToContents);
    viewBox_->addItem(views_.front().name);
    addToBar(viewBox_);
    connect(viewBox_, &QComboBox::currentIndexChanged, this, &TimePlot::setView);
  }
  if (viewBox_) viewBox_->addItem(name);
  if (index == 0) setView(0);
  return index;
}

void TimePlot::setView(int index) {
  if (index < 0 || index >= int(views_.size())) return;
  view_ = index;
  if (viewBox_ && viewBox_->currentIndex() != index) viewBox_->setCurrentIndex(index);
  const View& v = views_[size_t(index)];
  for (int i = 0; i < int(graphs_.size()); ++i) {
    QCPGraph* g = graphs_[size_t(i)];
    const bool shown = std::find(v.series.begin(), v.series.end(), i) != v.series.end();
    g->setVisible(shown);
    if (shown)
      g->addToLegend();
    else
      g->removeFromLegend();
  }
  plot_->yAxis->setLabel(v.yLabel);
  dirty_ = true;
  if (paused_)
    plot_->replot(QCustomPlot::rpQueuedReplot);  // the axes stay where the user put them
  else
    refresh();
}

bool TimePlot::seriesShown(int index) const {
  return index >= 0 && index < int(graphs_.size()) && graphs_[size_t(index)]->visible();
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
    if (!g->visible()) continue;
    bool ok = false;
    const QCPRange r = g->data()->valueRange(ok);
    if (!ok) continue;
    y = found ? QCPRange(std::min(y.lower, r.lower), std::max(y.upper, r.upper)) : r;
    found = true;
  }
  if (found) {
    // A flat series (all 0 V before a run moves) gets ±1 unit (or ±10 % of its value), not a
    // 1·10⁻⁹ axis.
    const double flat = std::max(1.0, 0.1 * std::max(std::abs(y.lower), std::abs(y.upper)));
    const double pad = y.size() > 1e-9 * flat ? 0.05 * y.size() : flat;
    plot_->yAxis->setRange(y.lower - pad, y.upper + pad);
  }
  plot_->replot(QCustomPlot::rpQueuedReplot);
}

QString TimePlot::csvColumn(const QString& name, const QString& unit) {
  auto ascii = [](const QString& text) {
    QString out;
    for (const QChar c : text) {
      const char16_t u = c.unicode();
      if (u == 0x00B5 || u == 0x03BC)
        out += 'u';
      else if (u == 0x03B8)
        out += QStringLiteral("theta");
      else if (u == 0x0304)  // combining macron: d̄ → dbar
        out += QStringLiteral("bar");
      else if (u == 0x0113)  // ē
        out += QStringLiteral("ebar");
      else if (u < 128 && c.isLetterOrNumber())
        out += c;
      else
        out += '_';
    }
    return out;
  };
  QString col = ascii(name) + '_' + ascii(unit);
  while (col.contains(QStringLiteral("__"))) col.replace(QStringLiteral("__"), QStringLiteral("_"));
  while (col.startsWith('_')) col.remove(0, 1);
  while (col.endsWith('_')) col.chop(1);
  return col;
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
  const int open = yUnit_.lastIndexOf('['), close = yUnit_.lastIndexOf(']');
  const QString unit = open >= 0 && close > open ? yUnit_.mid(open + 1, close - open - 1) : yUnit_;
  for (const QCPGraph* g : graphs_) s << ',' << csvColumn(g->name(), unit);
  s << '\n';
  for (const auto& [t, cells] : rows) {
    s << QString::number(t, 'g', 12);
    for (size_t i = 0; i < graphs_.size(); ++i) s << ',' << (i < cells.size() ? cells[i] : QString());
    s << '\n';
  }
  return out;
}

}  // namespace mtp
