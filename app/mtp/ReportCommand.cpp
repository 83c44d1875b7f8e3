// `mtp report RUN.mtprun --format pdf|html|csv --out FILE`: the measurement report of a run, drawn
// by the same renderer as the GUI's File → Export report (widgets' ReportRenderer). The run file
// is opened read-only and never modified. Runs without a display (Qt offscreen platform).
#include <QApplication>
#include <clocale>
#include <filesystem>
#include <fstream>

#include "CliSupport.h"
#include "CommandRegistry.h"
#include "mtp/io/RunCsv.h"
#include "mtp/io/RunFileReader.h"
#include "mtp/io/RunReport.h"
#include "mtp/widgets/ReportBuilder.h"
#include "mtp/widgets/ReportRenderer.h"

namespace mtp::cli {
namespace {

struct Options {
  std::string run;
  std::string format;
  std::string out;
  std::string table = "auto";
};

/// The QApplication QCustomPlot needs, on the offscreen platform; C locale kept for numbers.
QApplication& offscreenApp() {
  static int argc = 1;
  static char name[] = "mtp";
  static char* argv[] = {name, nullptr};
  qputenv("QT_QPA_PLATFORM", "offscreen");
  static QApplication app(argc, argv);
  std::setlocale(LC_ALL, "C");
  return app;
}

Runner setup(CLI::App& sub) {
  auto o = std::make_shared<Options>();
  sub.add_option("RUN", o->run, "run file (.mtprun)")->required();
  sub.add_option("--format", o->format, "pdf, html or csv (default: from the --out extension)")
      ->check(CLI::IsMember({"pdf", "html", "csv"}));
  sub.add_option("--out", o->out, "output file")->required();
  sub.add_option("--table", o->table, "csv only: auto (ticks, else frames), ticks, frames, targets, events")
      ->check(CLI::IsMember({"auto", "ticks", "frames", "targets", "events"}));
  return [o] {
    std::string format = o->format;
    if (format.empty()) {
      const std::string ext = std::filesystem::path(o->out).extension().string();
      if (ext == ".pdf")
        format = "pdf";
      else if (ext == ".html" || ext == ".htm")
        format = "html";
      else if (ext == ".csv")
        format = "csv";
      else
        throw UsageError("--format not given and the --out extension '" + ext + "' is not .pdf, .html or .csv");
    }
    std::error_code ec;
    if (std::filesystem::equivalent(o->run, o->out, ec)) throw UsageError("--out must not be the run file itself");
    auto run = RunFileReader::open(o->run);
    if (!run.ok()) throw UsageError(run.error().message);
    nlohmann::json result{{"ok", true},
                          {"format", format},
                          {"out", o->out},
                          {"run", o->run},
                          {"kind", run->summary().kind},
                          {"status", toString(run->summary().status)}};
    if (format == "csv") {
      RunCsvTable table = RunCsvTable::Auto;
      parseRunCsvTable(o->table, table);
      std::ofstream out(o->out, std::ios::binary | std::ios::trunc);
      if (!out) throw std::runtime_error("cannot write '" + o->out + "'");
      auto rows = writeRunCsv(*run, table, out);
      if (!rows.ok()) throw std::runtime_error(rows.error().message);
      out.close();
      if (!out) throw std::runtime_error("cannot write '" + o->out + "'");
      result["rows"] = *rows;
    } else {
      auto report = buildRunReport(*run);
      if (!report.ok()) throw std::runtime_error(report.error().message);
      offscreenApp();
      const QString path = QString::fromStdString(o->out);
      const Status st =
          format == "pdf" ? ReportRenderer::writePdf(*report, path) : ReportRenderer::writeHtml(*report, path);
      if (!st.ok()) throw std::runtime_error(st.error().message);
      result["sections"] = report->sections.size();
    }
    printJsonLine(result);
    return 0;
  };
}

const bool kRegistered =
    registerCommand({"report", "Write a run's measurement report (PDF, HTML) or its data (CSV)", &setup});

}  // namespace
}  // namespace mtp::cli
