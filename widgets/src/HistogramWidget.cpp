#include "mtp/widgets/HistogramWidget.h"

#include <QPainter>
#include <algorithm>
#include <cmath>

namespace mtp {

HistogramWidget::HistogramWidget(QWidget* parent) : QWidget(parent) { setMinimumSize(128, 60); }

void HistogramWidget::setStatistics(const FrameHistogram& stats) {
  stats_ = stats;
  update();
}

void HistogramWidget::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.fillRect(rect(), QColor(25, 25, 25));
  if (stats_.pixelCount == 0) return;
  const int peak = *std::max_element(stats_.histogram.begin(), stats_.histogram.end());
  const double logPeak = std::log1p(double(peak));
  const double binW = double(width()) / 256.0;
  for (int level = 0; level < 256; ++level) {
    const int n = stats_.histogram[level];
    if (n == 0) continue;
    const double h = (height() - 2) * std::log1p(double(n)) / logPeak;
    const QColor c = (level >= kSaturatedLevelDn && stats_.saturated()) ? QColor(255, 50, 50) : QColor(180, 180, 180);
    p.fillRect(QRectF(level * binW, height() - h, std::max(binW, 1.0), h), c);
  }
  p.setPen(QPen(QColor(0, 200, 255), 1, Qt::DashLine));
  p.drawLine(QPointF((stats_.minLevel + 0.5) * binW, 0), QPointF((stats_.minLevel + 0.5) * binW, height()));
  p.drawLine(QPointF((stats_.maxLevel + 0.5) * binW, 0), QPointF((stats_.maxLevel + 0.5) * binW, height()));
}

}  // namespace mtp
