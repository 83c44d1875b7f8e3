// PDF/HTML reports of the fixture runs: page count and text checked with poppler (pdfinfo,
// pdftotext), numbers in the C locale even under a German application locale.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <unistd.h>

#include <QFile>
#include <QLocale>
#include <array>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "mtp/widgets/ReportBuilder.h"
#include "mtp/widgets/ReportRenderer.h"
#include "mtp/widgets/WorkbenchErrc.h"

namespace fs = std::filesystem;
using namespace mtp;

namespace {

std::string capture(const std::string& cmd) {
  std::string out;
  FILE* p = popen((cmd + " 2>/dev/null").c_str(), "r");
  if (!p) return out;
  std::array<char, 4096> buf{};
  std::size_t n = 0;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) out.append(buf.data(), n);
  pclose(p);
  return out;
}

bool havePoppler() { return capture("command -v pdftotext").size() > 0 && capture("command -v pdfinfo").size() > 0; }

int pages(const fs::path& pdf) {
  const std::string info = capture("pdfinfo '" + pdf.string() + "'");
  const auto at = info.find("Pages:");
  return at == std::string::npos ? -1 : std::stoi(info.substr(at + 6));
}

/// pdftotext without layout, whitespace collapsed to single spaces.
std::string pdfText(const fs::path& pdf) {
  std::string t = capture("pdftotext -enc UTF-8 '" + pdf.string() + "' -");
  std::string out;
  for (char c : t) {
    const bool space = c == '\n' || c == '\r' || c == '\t' || c == ' ' || c == '\f';
    if (space) {
      if (!out.empty() && out.back() != ' ') out += ' ';
    } else {
      out += c;
    }
  }
  return out;
}

fs::path pdfOf(const std::string& fixture) {
  const fs::path dir = fs::temp_directory_path() / ("mtp-report-test-" + std::to_string(getpid()));
  fs::create_directories(dir);
  auto run = RunFileReader::open(fs::path(MTP_SOURCE_DIR) / "tests/fixtures/runs" / fixture);
  EXPECT_TRUE(run.ok());
  auto rep = buildRunReport(*run);
  EXPECT_TRUE(rep.ok());
  const fs::path out = dir / (fixture + ".pdf");
  const Status st = ReportRenderer::writePdf(*rep, QString::fromStdString(out.string()));
  EXPECT_TRUE(st.ok()) << (st.ok() ? "" : st.error().message);
  return out;
}

}  // namespace

TEST(ReportRenderer, TrajectoryPdfHasPathStatisticsAndSettings) {
  if (!havePoppler()) GTEST_SKIP() << "poppler-utils not installed";
  QLocale::setDefault(QLocale(QLocale::German, QLocale::Germany));  // must not leak into numbers
  const fs::path pdf = pdfOf("trajectory.mtprun");
  QLocale::setDefault(QLocale::c());
  const int n = pages(pdf);
  EXPECT_GE(n, 3);
  EXPECT_LE(n, 6);
  const std::string text = pdfText(pdf);
  for (const char* want : {"Trajectory run report", "square-2mm", "hybrid", "Largest deviations from the path",
                           "Desired and actual in-plane motion", "Output velocity", "Predictor error",
                           "Control voltage", "Deviation statistics", "Controller settings", "controller.pid.kp", "µm",
                           "[s]", "[V]", "rad", "1000.0", "29.99"}) {
    EXPECT_NE(text.find(want), std::string::npos) << "missing '" << want << "'";
  }
  EXPECT_EQ(text.find("1000,0"), std::string::npos) << "decimal comma leaked";
}

TEST(ReportRenderer, ResolutionPdfHasTable45AndNormalPlots) {
  if (!havePoppler()) GTEST_SKIP() << "poppler-utils not installed";
  const fs::path pdf = pdfOf("resolution.mtprun");
  EXPECT_GE(pages(pdf), 2);
  const std::string text = pdfText(pdf);
  for (const char* want : {"Resolution test report", "resolution 6σ", "Normal probability plot", "LSL", "USL",
                           "z-value", "θ", "resolution-100"}) {
    EXPECT_NE(text.find(want), std::string::npos) << "missing '" << want << "'";
  }
}

TEST(ReportRenderer, DisplacementAndPointToPointPdfs) {
  if (!havePoppler()) GTEST_SKIP() << "poppler-utils not installed";
  const std::string disp = pdfText(pdfOf("displacement.mtprun"));
  for (const char* want : {"Displacement test report", "Table 4.2", "Regression", "slope", "0.994"}) {
    EXPECT_NE(disp.find(want), std::string::npos) << "missing '" << want << "'";
  }
  const fs::path p2p = pdfOf("point_to_point.mtprun");
  EXPECT_GE(pages(p2p), 2);
  const std::string iso = pdfText(p2p);
  for (const char* want : {"ISO 230-2", "Axis results", "repeatability", "reversal", "Positioning deviation"}) {
    EXPECT_NE(iso.find(want), std::string::npos) << "missing '" << want << "'";
  }
}

TEST(ReportRenderer, HtmlHasTablesAndEmbeddedPlots) {
  auto run = RunFileReader::open(fs::path(MTP_SOURCE_DIR) / "tests/fixtures/runs/resolution.mtprun");
  ASSERT_TRUE(run.ok());
  auto rep = buildRunReport(*run);
  ASSERT_TRUE(rep.ok());
  const fs::path out = fs::temp_directory_path() / ("mtp-report-" + std::to_string(getpid()) + ".html");
  ASSERT_TRUE(ReportRenderer::writeHtml(*rep, QString::fromStdString(out.string())).ok());
  QFile f(QString::fromStdString(out.string()));
  ASSERT_TRUE(f.open(QIODevice::ReadOnly));
  const QString html = QString::fromUtf8(f.readAll());
  EXPECT_TRUE(html.contains("<table>"));
  EXPECT_EQ(html.count("data:image/png;base64,"), 6);
  EXPECT_TRUE(html.contains("resolution 6σ"));
  fs::remove(out);
}

TEST(ReportRenderer, PlotImageIsDrawn) {
  ReportPlot p;
  p.title = "test";
  p.x_label = "t [s]";
  p.y_label = "x [µm]";
  p.series.push_back(ReportSeries{"a", {0, 1, 2}, {0, 1, 0}, ReportSeries::Style::Line, 1});
  const QImage img = ReportRenderer::renderPlot(p, QSize(300, 200));
  ASSERT_EQ(img.size(), QSize(300, 200));
  int colored = 0;
  for (int y = 0; y < img.height(); ++y) {
    for (int x = 0; x < img.width(); ++x) {
      const QColor c = img.pixelColor(x, y);
      colored += c.red() > 150 && c.green() < 120 && c.blue() < 80;  // the red series
    }
  }
  EXPECT_GT(colored, 50);
}

TEST(ReportRenderer, UnwritablePathIsAnError) {
  ReportPlot p;
  RunReport r;
  r.title = "x";
  const Status st = ReportRenderer::writeHtml(r, "/nonexistent-dir/x.html");
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.error().code, WorkbenchErrc::ReportWrite);
  EXPECT_NE(st.error().message.find("/nonexistent-dir/x.html"), std::string::npos);
}

TEST(ReportRenderer, AFailedWriteLeavesNoTruncatedReport) {
  // Under a 16 KiB file-size limit (write() fails as on a full disk): both formats fail with the
  // reason, and the file that was there before is still there, untouched.
  auto run = RunFileReader::open(fs::path(MTP_SOURCE_DIR) / "tests/fixtures/runs/trajectory.mtprun");
  ASSERT_TRUE(run.ok());
  auto rep = buildRunReport(*run);
  ASSERT_TRUE(rep.ok());
  const fs::path dir = fs::temp_directory_path() / ("mtp-report-limit-" + std::to_string(getpid()));
  fs::create_directories(dir);
  std::signal(SIGXFSZ, SIG_IGN);
  rlimit old{};
  ASSERT_EQ(getrlimit(RLIMIT_FSIZE, &old), 0);
  for (const char* ext : {"pdf", "html"}) {
    const fs::path out = dir / (std::string("limited.") + ext);
    { std::ofstream(out) << "previous"; }
    rlimit lim = old;
    lim.rlim_cur = 16 * 1024;
    ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &lim), 0);
    const QString path = QString::fromStdString(out.string());
    const Status st =
        std::string(ext) == "pdf" ? ReportRenderer::writePdf(*rep, path) : ReportRenderer::writeHtml(*rep, path);
    ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &old), 0);
    ASSERT_FALSE(st.ok()) << ext;
    EXPECT_EQ(st.error().code, WorkbenchErrc::ReportWrite);
    EXPECT_NE(st.error().message.find(out.string()), std::string::npos) << st.error().message;
    std::ifstream in(out);
    std::string content;
    std::getline(in, content);
    EXPECT_EQ(content, "previous") << ext << ": not replaced by a truncated report";
  }
  std::signal(SIGXFSZ, SIG_DFL);
  for (const auto& e : fs::directory_iterator(dir))
    EXPECT_EQ(e.path().filename().string().rfind("limited.", 0), 0u) << e.path();
  fs::remove_all(dir);
}
