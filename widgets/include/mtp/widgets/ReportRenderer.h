#pragma once
// Draws a RunReport (mtp/io/RunReport.h) as a PDF (A4, QPdfWriter) or a self-contained HTML page
// (plots embedded as PNG), with the plots drawn by QCustomPlot as in the GUI. Used by
// `mtp report` and by the GUI's File → Export report. Needs a QApplication (QCustomPlot is a
// widget; the offscreen platform is enough). GUI thread (or the thread owning the QApplication).

#include <QImage>
#include <QSize>
#include <QString>

#include "mtp/base/Result.h"
#include "mtp/io/RunReport.h"
#include "mtp/widgets/ReportBuilder.h"

namespace mtp {

/// Renders report models to files.
class ReportRenderer {
 public:
  /// Writes `report` as a PDF to `path` (A4 portrait, vector plots, selectable text).
  /// Error WorkbenchErrc::ReportWrite naming the path when the file cannot be written.
  static Status writePdf(const RunReport& report, const QString& path);
  /// Writes `report` as one HTML file (UTF-8, tables as <table>, plots as embedded PNG).
  static Status writeHtml(const RunReport& report, const QString& path);
  /// One plot as an image of `size` pixels (white background).
  static QImage renderPlot(const ReportPlot& plot, QSize size);
  /// Convenience: opens the run, builds its report and writes `format` ("pdf", "html" or "csv";
  /// csv = the run's full-rate time series) to `outPath`, with what `options` add (operator and
  /// environment). Errors from the reader and the writers.
  static Status exportRun(const QString& runPath, const QString& format, const QString& outPath,
                          const ReportOptions& options = {});
};

}  // namespace mtp
