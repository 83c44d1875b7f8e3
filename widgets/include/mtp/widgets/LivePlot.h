#pragma once
// Base of the live plots: a QCustomPlot with Pause / Clear / Export (PNG, SVG, PDF at a chosen size
// with a title; CSV of the visible range) buttons. Samples are appended by the GUI thread when it drains the runtime's
// queues; the plot keeps only the last `windowS` seconds (a ring buffer sized in seconds) and replots on refresh().

#include <QSize>
#include <QString>
#include <QWidget>

class QCustomPlot;
class QToolButton;
class QLabel;
class QHBoxLayout;
class QResizeEvent;

namespace mtp {

/// How a plot is drawn into an image file.
struct PlotExportOptions {
  QSize size;     ///< pixels (PNG, SVG) or points (PDF); empty: the widget's size (PNG at 2× scale)
  QString title;  ///< drawn above the plot; empty: none
};

/// QCustomPlot + toolbar; subclasses own the graphs and the CSV of the visible range.
class LivePlot : public QWidget {
  Q_OBJECT
 public:
  explicit LivePlot(const QString& title, QWidget* parent = nullptr);

  QCustomPlot* plot() const { return plot_; }
  /// Paused: new samples are dropped and the axes stay where they are, so the user can zoom/pan.
  bool isPaused() const { return paused_; }
  void setPaused(bool paused);
  /// Seconds of history kept.
  double windowS() const { return windowS_; }
  void setWindowS(double seconds);

  /// Removes all samples.
  virtual void clear() = 0;
  /// Trims to the window, rescales and replots (called by the owner at 30-60 Hz).
  virtual void refresh() = 0;
  /// Number of points currently held (all graphs).
  virtual int pointCount() const = 0;
  /// CSV (header line + rows) of the samples inside the visible axis range.
  virtual QString visibleCsv() const = 0;

  /// Writes the visible range to `file`: .png, .svg, .pdf (drawn as `options` say) or .csv by
  /// suffix. False + `error` on failure (unknown suffix, a size outside 16…10000, a write error).
  bool exportTo(const QString& file, QString* error = nullptr, const PlotExportOptions& options = {}) const;
  const QString& title() const { return title_; }

 protected:
  void resizeEvent(QResizeEvent* event) override;
  /// Puts `widget` in the title bar, left of Pause (a subclass's own control).
  void addToBar(QWidget* widget);

  QCustomPlot* plot_;
  bool paused_ = false;
  double windowS_ = 30.0;

 private:
  void exportDialog();
  QToolButton* pauseButton_;
  QHBoxLayout* bar_;
  QString title_;
};

}  // namespace mtp
