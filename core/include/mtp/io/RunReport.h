#pragma once
// The measurement report of one run as plain data (sections of text, tables and plot series),
// built from a run file by widgets' buildRunReport() (ReportBuilder.h: it uses the analysis
// statistics) and drawn by widgets' ReportRenderer (PDF/HTML) —
// the same model for `mtp report` and the GUI's File → Export report. Numbers are formatted in
// the C locale (std::to_chars) whatever the process locale; units sit in every column header
// and axis label (µm, s, V, rad).

#include <string>
#include <vector>

namespace mtp {

/// A table; column headers carry units ("mean [µm]"); cells are already formatted.
struct ReportTable {
  std::string title;
  std::vector<std::string> columns;
  std::vector<std::vector<std::string>> rows;
  std::string note;  ///< Below the table (definitions, equation numbers).
  bool operator==(const ReportTable&) const = default;
};

/// One data series of a plot.
struct ReportSeries {
  enum class Style { Line, Points, DashedLine, Bars };  ///< Bars: histogram, x = bin centres.
  std::string name;
  std::vector<double> x, y;
  Style style = Style::Line;
  int color = 0;  ///< Palette index (renderer's palette: blue, red, green, orange, purple, grey).
  bool operator==(const ReportSeries&) const = default;
};

/// A labelled point marked on a plot (e.g. the largest path deviations, Fig 6.30).
struct ReportMark {
  double x = 0, y = 0;
  std::string label;
  bool operator==(const ReportMark&) const = default;
};

/// A vertical marker line (e.g. LSL/USL, Fig 4.16).
struct ReportLine {
  double x = 0;
  std::string label;
  bool operator==(const ReportLine&) const = default;
};

/// A 2-D plot: axis labels include units ("x [µm]").
struct ReportPlot {
  std::string title;
  std::string x_label, y_label;
  std::vector<ReportSeries> series;
  std::vector<ReportMark> marks;
  std::vector<ReportLine> vlines;
  bool equal_axes = false;  ///< Same scale on x and y (paths).
  bool operator==(const ReportPlot&) const = default;
};

/// A titled section of a report.
struct ReportSection {
  std::string title;
  std::vector<std::string> paragraphs;
  std::vector<ReportTable> tables;
  std::vector<ReportPlot> plots;
  bool operator==(const ReportSection&) const = default;
};

/// The whole report.
struct RunReport {
  std::string title;
  std::string subtitle;
  std::vector<ReportSection> sections;
  bool operator==(const RunReport&) const = default;
};

/// `v` with `decimals` digits after the point, C locale; "n/a" for NaN.
std::string formatFixed(double v, int decimals);
/// Shortest round-trip representation of `v`, C locale ("" for NaN).
std::string formatExact(double v);

}  // namespace mtp
