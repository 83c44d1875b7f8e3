#pragma once
// Live plot of one or more quantities against run time (velocity, predictor error, control voltage).
// x: run time in s; y: the quantity in the unit given at construction. GUI thread.

#include <QColor>
#include <QString>
#include <vector>

#include "mtp/widgets/LivePlot.h"

class QCPGraph;
class QComboBox;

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
  /// A view shows only `series` (indices from addSeries) under its own y label `yLabel`; the other
  /// series keep their samples but are hidden, out of the legend and out of the y range. The first
  /// view added is shown; from the second on, a selector (objectName "plotView") sits in the title
  /// bar. Returns the view's index. Without views every series is shown.
  int addView(const QString& name, const QString& yLabel, const std::vector<int>& series);
  /// Shows view `index` (ignored when out of range).
  void setView(int index);
  int view() const { return view_; }
  /// Whether series `index` is drawn in the current view.
  bool seriesShown(int index) const;
  /// Appends (t, value) to series `index`; t in s, non-decreasing per series. Dropped while paused.
  void append(int index, double tS, double value);

  void clear() override;
  void refresh() override;
  int pointCount() const override;
  /// Visible range as CSV: t_s, then one csvColumn() per series.
  QString visibleCsv() const override;

 private:
  struct View {
    QString name, yLabel;
    std::vector<int> series;
  };
  std::vector<QCPGraph*> graphs_;
  std::vector<View> views_;
  int view_ = -1;
  QComboBox* viewBox_ = nullptr;
  QString yUnit_;
  double latestT_ = 0;
  bool dirty_ = false;
};

}  // namespace mtp
