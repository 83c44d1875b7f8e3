// ReportRenderer: paginated PDF via QPdfWriter + QCPPainter, HTML with embedded PNG plots.
#include "mtp/widgets/ReportRenderer.h"

#include <qcustomplot.h>

#include <QBuffer>
#include <QFile>
#include <QFontMetricsF>
#include <QPdfWriter>
#include <QTextStream>
#include <algorithm>
#include <cmath>

#include "mtp/GitHash.h"
#include "mtp/io/AtomicOutputFile.h"
#include "mtp/io/IoErrc.h"
#include "mtp/io/RunCsv.h"
#include "mtp/widgets/PlotLegend.h"
#include "mtp/widgets/ReportBuilder.h"
#include "mtp/widgets/WorkbenchErrc.h"

namespace mtp {
namespace {

const QColor kPalette[] = {QColor(0, 114, 189),  QColor(217, 83, 25),  QColor(119, 172, 48),
                           QColor(237, 177, 32), QColor(126, 47, 142), QColor(110, 110, 110)};
const char* kFont = "DejaVu Sans";

QColor paletteColor(int i) { return kPalette[static_cast<std::size_t>(std::abs(i)) % std::size(kPalette)]; }
QString q(const std::string& s) { return QString::fromStdString(s); }

/// Fills a QCustomPlot with `p`; `w`×`h` is the size it will be drawn at.
void setupPlot(QCustomPlot& cp, const ReportPlot& p, int w, int h, double fontScale) {
  cp.setGeometry(0, 0, w, h);
  QFont f(kFont);
  f.setPointSizeF(7.5 * fontScale);
  cp.setFont(f);
  cp.xAxis->setLabelFont(f);
  cp.yAxis->setLabelFont(f);
  cp.xAxis->setTickLabelFont(f);
  cp.yAxis->setTickLabelFont(f);
  cp.xAxis->setLabel(q(p.x_label));
  cp.yAxis->setLabel(q(p.y_label));
  // Tick labels in the C locale, whatever the application's locale.
  cp.setLocale(QLocale::c());
  auto* title =
      new QCPTextElement(&cp, q(p.title), QFont(kFont, static_cast<int>(std::lround(8.5 * fontScale)), QFont::Bold));
  cp.plotLayout()->insertRow(0);
  cp.plotLayout()->addElement(0, 0, title);
  bool any = false;
  for (const ReportSeries& s : p.series) {
    if (s.x.empty()) continue;
    QVector<double> x(s.x.begin(), s.x.end()), y(s.y.begin(), s.y.end());
    const QColor c = paletteColor(s.color);
    if (s.style == ReportSeries::Style::Bars) {
      auto* bars = new QCPBars(cp.xAxis, cp.yAxis);
      bars->setData(x, y);
      bars->setWidth(x.size() > 1 ? (x[1] - x[0]) * 0.95 : 1.0);
      bars->setPen(QPen(c.darker(130)));
      bars->setBrush(QColor(c.red(), c.green(), c.blue(), 140));
      bars->setName(q(s.name));
    } else {
      QPen pen(c, 1.2 * fontScale);
      if (s.style == ReportSeries::Style::DashedLine) pen.setStyle(Qt::DashLine);
      const bool monotonic = std::is_sorted(s.x.begin(), s.x.end());
      QCPAbstractPlottable* pl = nullptr;
      if (monotonic) {
        QCPGraph* g = cp.addGraph();
        g->setData(x, y, true);
        if (s.style == ReportSeries::Style::Points) {
          g->setLineStyle(QCPGraph::lsNone);
          g->setScatterStyle(QCPScatterStyle(QCPScatterStyle::ssCircle, c, 3.5 * fontScale));
        }
        pl = g;
      } else {  // parametric (paths): keep the order of the points
        auto* curve = new QCPCurve(cp.xAxis, cp.yAxis);
        curve->setData(x, y);
        if (s.style == ReportSeries::Style::Points) {
          curve->setLineStyle(QCPCurve::lsNone);
          curve->setScatterStyle(QCPScatterStyle(QCPScatterStyle::ssCircle, c, 3.5 * fontScale));
        }
        pl = curve;
      }
      pl->setPen(pen);
      pl->setName(q(s.name));
      if (s.name.empty()) pl->removeFromLegend();
    }
    any = true;
  }
  cp.rescaleAxes();
  for (QCPAxis* ax : {cp.xAxis, cp.yAxis}) {
    QCPRange r = ax->range();
    const double pad = r.size() > 0 ? r.size() * 0.05 : 1.0;
    ax->setRange(r.lower - pad, r.upper + pad);
  }
  // Bars start at zero.
  for (const ReportSeries& s : p.series) {
    if (s.style == ReportSeries::Style::Bars && !s.y.empty()) {
      cp.yAxis->setRange(0, *std::max_element(s.y.begin(), s.y.end()) * 1.15);
    }
  }
  // Marker lines (LSL/USL) stay inside the visible range.
  for (const ReportLine& l : p.vlines) {
    const QCPRange r = cp.xAxis->range();
    const double pad = r.size() * 0.04;
    cp.xAxis->setRange(std::min(r.lower, l.x - pad), std::max(r.upper, l.x + pad));
  }
  for (const ReportLine& l : p.vlines) {
    auto* line = new QCPItemStraightLine(&cp);
    line->point1->setCoords(l.x, 0);
    line->point2->setCoords(l.x, 1);
    line->setPen(QPen(QColor(200, 0, 0), 1.0 * fontScale, Qt::DashLine));
    auto* label = new QCPItemText(&cp);
    label->position->setTypeY(QCPItemPosition::ptAxisRectRatio);
    label->position->setCoords(l.x, 0.02);
    label->setPositionAlignment(Qt::AlignTop | Qt::AlignHCenter);
    label->setText(q(l.label));
    label->setFont(f);
    label->setColor(QColor(200, 0, 0));
  }
  cp.legend->setFont(f);
  placeLegendBelow(cp, 3, any && p.series.size() > 1);
  cp.replot();
  if (p.equal_axes) {
    cp.xAxis->setScaleRatio(cp.yAxis, 1.0);
    // Make sure both data ranges stay visible: widen whichever axis is too short.
    double xr = 0, yr = 0;
    for (int i = 0; i < cp.plottableCount(); ++i) {
      bool ok = false;
      const QCPRange gx = cp.plottable(i)->getKeyRange(ok);
      const QCPRange gy = cp.plottable(i)->getValueRange(ok);
      xr = std::max(xr, gx.size());
      yr = std::max(yr, gy.size());
    }
    if (cp.yAxis->range().size() < yr * 1.05) {
      cp.yAxis->setRange(cp.yAxis->range().center(), yr * 1.1, Qt::AlignCenter);
      cp.xAxis->setScaleRatio(cp.yAxis, 1.0);
    }
  }
  // Marks: a rectangle around each point and its label (the highlighted areas of Fig 6.30 a).
  const double bx = cp.xAxis->range().size() * 0.035, by = cp.yAxis->range().size() * 0.035;
  for (const ReportMark& m : p.marks) {
    auto* rect = new QCPItemRect(&cp);
    rect->topLeft->setCoords(m.x - bx, m.y + by);
    rect->bottomRight->setCoords(m.x + bx, m.y - by);
    rect->setPen(QPen(QColor(200, 0, 0), 1.2 * fontScale));
    auto* label = new QCPItemText(&cp);
    label->position->setCoords(m.x + bx, m.y + by);
    label->setPositionAlignment(Qt::AlignBottom | Qt::AlignLeft);
    label->setText(q(m.label));
    label->setFont(f);
    label->setColor(QColor(200, 0, 0));
  }
  cp.replot();
}

// ---- PDF layout (72 dpi: one unit = one point)

class PdfLayout {
 public:
  PdfLayout(QPdfWriter& w, QCPPainter& p) : writer_(w), painter_(p) {
    page_ = QRectF(0, 0, w.width(), w.height()).adjusted(kMargin, kMargin, -kMargin, -kMargin - 14);
    y_ = page_.top();
  }
  void title(const QString& t, const QString& sub) {
    setFont(16, true);
    drawWrapped(t, 6);
    setFont(9, false);
    drawWrapped(sub, 10);
  }
  void heading(const QString& t) {
    need(60);
    setFont(12.5, true);
    y_ += 4;
    drawWrapped(t, 4);
    painter_.setPen(QPen(QColor(0, 114, 189), 0.8));
    painter_.drawLine(QPointF(page_.left(), y_), QPointF(page_.right(), y_));
    y_ += 6;
  }
  void paragraph(const QString& t) {
    setFont(9, false);
    drawWrapped(t, 6);
  }
  void table(const ReportTable& t) {
    const double size = t.columns.size() > 8 ? 6.5 : (t.columns.size() > 5 ? 7.5 : 8.5);
    QFont f(kFont);
    f.setPointSizeF(size);
    QFont fb = f;
    fb.setBold(true);
    const QFontMetricsF fm(f), fmb(fb);
    const double rowH = fm.height() + 4;
    // Column widths proportional to their widest cell, scaled to the page width.
    std::vector<double> w(t.columns.size(), 0.0);
    for (std::size_t c = 0; c < t.columns.size(); ++c) {
      w[c] = fmb.horizontalAdvance(q(t.columns[c])) + 8;
      for (const auto& r : t.rows) {
        if (c < r.size()) w[c] = std::max(w[c], fm.horizontalAdvance(q(r[c])) + 8);
      }
    }
    double total = 0;
    for (double x : w) total += x;
    const double scale = total > page_.width() ? page_.width() / total : 1.0;
    for (double& x : w) x *= scale;
    need(rowH * std::min<std::size_t>(t.rows.size() + 2, 6) + 16);
    setFont(9, true);
    drawWrapped(q(t.title), 2);
    auto drawRow = [&](const std::vector<std::string>& cells, bool header) {
      if (y_ + rowH > page_.bottom()) {
        newPage();
      }
      double x = page_.left();
      painter_.setFont(header ? fb : f);
      if (header)
        painter_.fillRect(QRectF(page_.left(), y_, std::min(total * scale, page_.width()), rowH),
                          QColor(225, 235, 245));
      for (std::size_t c = 0; c < w.size(); ++c) {
        const QString text = c < cells.size() ? q(cells[c]) : QString();
        const QRectF cell(x + 3, y_, w[c] - 6, rowH);
        painter_.setPen(Qt::black);
        painter_.drawText(cell, Qt::AlignVCenter | (c == 0 ? Qt::AlignLeft : Qt::AlignLeft),
                          QFontMetricsF(painter_.font()).elidedText(text, Qt::ElideRight, cell.width()));
        x += w[c];
      }
      painter_.setPen(QPen(QColor(190, 190, 190), 0.4));
      painter_.drawLine(QPointF(page_.left(), y_ + rowH), QPointF(page_.left() + total * scale, y_ + rowH));
      y_ += rowH;
    };
    drawRow(t.columns, true);
    for (const auto& r : t.rows) drawRow(r, false);
    y_ += 4;
    if (!t.note.empty()) paragraph(q(t.note));
    y_ += 6;
  }
  void plot(const ReportPlot& p) {
    const double h = p.equal_axes ? 330 : 215;
    need(h + 8);
    QCustomPlot cp;
    setupPlot(cp, p, static_cast<int>(page_.width()), static_cast<int>(h), 1.0);
    painter_.save();
    painter_.translate(page_.left(), y_);
    cp.toPainter(&painter_, static_cast<int>(page_.width()), static_cast<int>(h));
    painter_.restore();
    y_ += h + 10;
  }
  void finish() { footer(); }

 private:
  static constexpr double kMargin = 42;
  void setFont(double pt, bool bold) {
    QFont f(kFont);
    f.setPointSizeF(pt);
    f.setBold(bold);
    painter_.setFont(f);
  }
  void drawWrapped(const QString& text, double after) {
    const QRectF box(page_.left(), y_, page_.width(), 2000);
    QRectF used = painter_.boundingRect(box, Qt::TextWordWrap | Qt::AlignLeft, text);
    if (y_ + used.height() > page_.bottom()) {
      newPage();
      used.moveTop(y_);
    }
    painter_.setPen(Qt::black);
    painter_.drawText(QRectF(page_.left(), y_, page_.width(), used.height() + 2), Qt::TextWordWrap | Qt::AlignLeft,
                      text);
    y_ += used.height() + after;
  }
  void need(double h) {
    if (y_ + h > page_.bottom() && y_ > page_.top()) newPage();
  }
  void footer() {
    ++pageNo_;
    QFont f(kFont);
    f.setPointSizeF(7);
    painter_.setFont(f);
    painter_.setPen(QColor(90, 90, 90));
    painter_.drawText(QRectF(page_.left(), page_.bottom() + 4, page_.width(), 12), Qt::AlignRight,
                      QStringLiteral("page %1").arg(pageNo_));
  }
  void newPage() {
    footer();
    writer_.newPage();
    y_ = page_.top();
  }
  QPdfWriter& writer_;
  QCPPainter& painter_;
  QRectF page_;
  double y_ = 0;
  int pageNo_ = 0;
};

QString html(const std::string& s) { return q(s).toHtmlEscaped(); }

}  // namespace

QImage ReportRenderer::renderPlot(const ReportPlot& plot, QSize size) {
  QCustomPlot cp;
  setupPlot(cp, plot, size.width(), size.height(), 1.4);
  return cp.toPixmap(size.width(), size.height(), 1.0).toImage();
}

namespace {

/// Writes `bytes` to `path` in one piece (AtomicOutputFile: temporary next to it, renamed when
/// complete; replaces an existing file — the caller decides whether it may). QSaveFile is not used:
/// it takes a short write (file-size limit, full disk) for a complete one.
Status saveWhole(const char* what, const QString& path, const QByteArray& bytes) {
  const std::string name = path.toStdString();
  auto out = AtomicOutputFile::create(name, true);
  if (!out.ok())
    return Status::fail(WorkbenchErrc::ReportWrite, std::string("cannot write ") + what + ": " + out.error().message);
  out->stream().write(bytes.constData(), bytes.size());
  if (Status st = out->commit(); !st.ok())
    return Status::fail(WorkbenchErrc::ReportWrite, std::string("cannot write ") + what + ": " + st.error().message);
  return Ok{};
}

}  // namespace

// Both writers draw into memory and write the file in one piece at the end: a failed write leaves
// the previous file (or none), never a truncated report.
Status ReportRenderer::writePdf(const RunReport& report, const QString& path) {
  QByteArray pdf;
  QBuffer device(&pdf);
  device.open(QIODevice::WriteOnly);
  QPdfWriter writer(&device);
  writer.setPageSize(QPageSize(QPageSize::A4));
  writer.setPageMargins(QMarginsF(0, 0, 0, 0));
  writer.setResolution(72);
  writer.setTitle(q(report.title));
  writer.setCreator(QStringLiteral("MTP Workbench " MTP_VERSION " (" MTP_GIT_HASH ")"));
  QCPPainter painter;
  if (!painter.begin(&writer)) {
    return Status::fail(WorkbenchErrc::ReportWrite, "cannot write PDF report '" + path.toStdString() + "'");
  }
  painter.setRenderHint(QPainter::Antialiasing);
  PdfLayout layout(writer, painter);
  layout.title(q(report.title), q(report.subtitle));
  for (const ReportSection& s : report.sections) {
    layout.heading(q(s.title));
    for (const auto& p : s.paragraphs) layout.paragraph(q(p));
    for (const auto& t : s.tables) layout.table(t);
    for (const auto& p : s.plots) layout.plot(p);
  }
  layout.finish();
  if (!painter.end())
    return Status::fail(WorkbenchErrc::ReportWrite, "cannot finish PDF report '" + path.toStdString() + "'");
  device.close();
  return saveWhole("PDF report", path, pdf);
}

Status ReportRenderer::writeHtml(const RunReport& report, const QString& path) {
  QString out;
  QTextStream s(&out);
  s << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>" << html(report.title)
    << "</title>\n<style>body{font-family:'DejaVu Sans',sans-serif;max-width:60em;margin:2em auto;color:#111}"
       "table{border-collapse:collapse;margin:.5em 0 1em}th,td{border:1px solid #bbb;padding:2px 6px;"
       "font-size:90%;text-align:left}th{background:#e1ebf5}h2{border-bottom:1px solid #0072bd}"
       "img{max-width:100%}</style></head><body>\n";
  s << "<h1>" << html(report.title) << "</h1>\n<p>" << html(report.subtitle) << "</p>\n";
  for (const ReportSection& sec : report.sections) {
    s << "<h2>" << html(sec.title) << "</h2>\n";
    for (const auto& p : sec.paragraphs) s << "<p>" << html(p) << "</p>\n";
    for (const auto& t : sec.tables) {
      s << "<table><caption>" << html(t.title) << "</caption>\n<tr>";
      for (const auto& c : t.columns) s << "<th>" << html(c) << "</th>";
      s << "</tr>\n";
      for (const auto& r : t.rows) {
        s << "<tr>";
        for (const auto& c : r) s << "<td>" << html(c) << "</td>";
        s << "</tr>\n";
      }
      s << "</table>\n";
      if (!t.note.empty()) s << "<p>" << html(t.note) << "</p>\n";
    }
    for (const auto& p : sec.plots) {
      const QImage img = renderPlot(p, p.equal_axes ? QSize(900, 900) : QSize(900, 420));
      QByteArray png;
      QBuffer buf(&png);
      buf.open(QIODevice::WriteOnly);
      img.save(&buf, "PNG");
      s << "<figure><img alt=\"" << html(p.title) << "\" src=\"data:image/png;base64," << png.toBase64()
        << "\"><figcaption>" << html(p.title) << "</figcaption></figure>\n";
    }
  }
  s << "</body></html>\n";
  s.flush();
  return saveWhole("HTML report", path, out.toUtf8());
}

Status ReportRenderer::exportRun(const QString& runPath, const QString& format, const QString& outPath,
                                 const ReportOptions& options) {
  auto run = RunFileReader::open(runPath.toStdString());
  if (!run.ok()) return run.error();
  if (format == QLatin1String("csv")) {
    // The caller chose outPath (the GUI asks before replacing a file): written whole or not at all.
    auto out = AtomicOutputFile::create(outPath.toStdString(), true);
    if (!out.ok()) return Status::fail(WorkbenchErrc::ReportWrite, out.error().message);
    auto rows = writeRunCsv(*run, RunCsvTable::Auto, out->stream());
    if (!rows.ok() && rows.error().code != IoErrc::OutputWrite) return rows.error();
    if (Status st = out->commit(); !st.ok()) return Status::fail(WorkbenchErrc::ReportWrite, st.error().message);
    return Ok{};
  }
  auto report = buildRunReport(*run, options);
  if (!report.ok()) return report.error();
  if (format == QLatin1String("pdf")) return writePdf(*report, outPath);
  if (format == QLatin1String("html")) return writeHtml(*report, outPath);
  return Status::fail(WorkbenchErrc::ReportFormat,
                      "unknown report format '" + format.toStdString() + "' (pdf, html or csv)");
}

}  // namespace mtp
