// `mtp report RUN.mtprun --format pdf|html|csv --out FILE`: the measurement report of a run, drawn
// by the same renderer as the GUI's File → Export report (widgets' ReportRenderer). The run file
// is opened read-only and never modified. Runs without a display (Qt offscreen platform).
// The output appears only when complete (temporary file + rename); an existing one is replaced only
// with --overwrite, the run file itself never. --operator, --temperature-c and --notes fill a
// calibration report's operator and environment fields (each replaces the run file's).
#include <QApplication>
#include <algorithm>
#include <cctype>
#include <clocale>
#include <filesystem>

#include "CliSupport.h"
#include "CommandRegistry.h"
#include "mtp/io/AtomicOutputFile.h"
#include "mtp/io/IoErrc.h"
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
  bool overwrite = false;
  ReportOptions report;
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
  sub.add_flag("--overwrite", o->overwrite, "replace an existing --out file");
  sub.add_option("--operator", o->report.conditions.operatorName,
                 "calibration reports: operator's name (replaces the run file's)");
  sub.add_option("--temperature-c", o->report.conditions.temperatureC,
                 "calibration reports: ambient temperature, °C (replaces the run file's)")
      ->check(CLI::Range(-50.0, 100.0));
  sub.add_option("--notes", o->report.conditions.notes, "calibration reports: notes (replace the run file's)");
  return [o] {
    std::string format = o->format;
    if (format.empty()) {
      std::string ext = std::filesystem::path(o->out).extension().string();
      std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
      if (ext == ".pdf")
        format = "pdf";
      else if (ext == ".html" || ext == ".htm")
        format = "html";
      else if (ext == ".csv")
        format = "csv";
      else
        throw UsageError("--format not given and the --out extension '" + ext + "' is not .pdf, .html or .csv");
    }
    checkOutputFile("--out", o->out, o->overwrite, {{"RUN", o->run}});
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
      auto out = AtomicOutputFile::create(o->out, o->overwrite);
      if (!out.ok()) throw std::runtime_error(out.error().message);
      auto rows = writeRunCsv(*run, table, out->stream());
      if (!rows.ok() && rows.error().code != IoErrc::OutputWrite) throw std::runtime_error(rows.error().message);
      if (Status st = out->commit(); !st.ok()) throw std::runtime_error(st.error().message);
      result["rows"] = *rows;
    } else {
      auto report = buildRunReport(*run, o->report);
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
