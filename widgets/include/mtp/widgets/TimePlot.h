#pragma once
// Live plot of one or more quantities against run time (velocity, predictor error, control voltage).
// x: run time in s; y: the quantity in the unit given at construction. GUI thread.

#include <QColor>
#include <QString>
#include <vector>

#include "mtp/widgets/LivePlot.h"

class QCPGraph;

namespace mtp {

/// Value-vs-time plot with named series, keeping the last windowS() seconds.
class TimePlot : public LivePlot {
  Q_OBJECT
 public:
  TimePlot(const QString& title, const QString& yUnit, QWidget* parent = nullptr);

  /// Adds a series; returns its index for append().
  int addSeries(const QString& name, const QColor& color, bool dashed = false);
  int seriesCount() const { return int(graphs_.size()); }
  /// Appends (t, value) to series `index`; t in s, non-decreasing per series. Dropped while paused.
  void append(int index, double tS, double value);

  void clear() override;
  void refresh() override;
  int pointCount() const override;
  QString visibleCsv() const override;

 private:
  std::vector<QCPGraph*> graphs_;
  QString yUnit_;
  double latestT_ = 0;
  bool dirty_ = false;
};

}  // namespace mtp
