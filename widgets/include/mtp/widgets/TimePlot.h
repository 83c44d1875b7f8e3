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
  /// `yLabel` is the y axis label; its unit is the text in its last [...] ("v [µm/s]" → µm/s), or
  /// the whole label when it has no brackets.
  TimePlot(const QString& title, const QString& yLabel, QWidget* parent = nullptr);

  /// Plain ASCII CSV column name of series `name` with unit `unit`: µ → u, θ → theta, a macron
  /// (d̄, ē) → "bar", every other non-alphanumeric run → "_" ("v_x actual", "µm/s" → v_x_actual_um_s).
  static QString csvColumn(const QString& name, const QString& unit);

  /// Adds a series; returns its index for append().
  int addSeries(const QString& name, const QColor& color, bool dashed = false);
  int seriesCount() const { return int(graphs_.size()); }
  /// Appends (t, value) to series `index`; t in s, non-decreasing per series. Dropped while paused.
  void append(int index, double tS, double value);

  void clear() override;
  void refresh() override;
  int pointCount() const override;
  /// Visible range as CSV: t_s, then one csvColumn() per series.
  QString visibleCsv() const override;

 private:
  std::vector<QCPGraph*> graphs_;
  QString yUnit_;
  double latestT_ = 0;
  bool dirty_ = false;
};

}  // namespace mtp
