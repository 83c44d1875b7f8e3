// `mtp report`: PDF/HTML/CSV from fixture runs, the run file left untouched, clear errors.
#include <gtest/gtest.h>
#include <unistd.h>

#include "CliRun.h"

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

namespace fs = std::filesystem;

namespace {

using cli_test::Output;

Output run(const std::string& cmd) { return cli_test::runShell(cmd + " 2>&1"); }
Output mtp(const std::string& args) { return cli_test::runMtp(args); }

fs::path tempDir() {
  const fs::path d = fs::temp_directory_path() / ("mtp-report-cli-" + std::to_string(getpid()));
  fs::create_directories(d);
  return d;
}

std::string bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

const fs::path kFixtures = fs::path(MTP_SOURCE_DIR) / "tests/fixtures/runs";

}  // namespace

TEST(ReportCommand, WritesPdfWithoutTouchingTheRunFile) {
  const fs::path dir = tempDir();
  const fs::path runFile = dir / "trajectory.mtprun";
  fs::copy_file(kFixtures / "trajectory.mtprun", runFile, fs::copy_options::overwrite_existing);
  const std::string before = bytes(runFile);
  const auto mtime = fs::last_write_time(runFile);
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  const fs::path pdf = dir / "report.pdf";
  const Output o = mtp("report " + runFile.string() + " --format pdf --out " + pdf.string());
  ASSERT_EQ(o.status, 0) << o.out;
  const auto j = nlohmann::json::parse(o.out.substr(o.out.find('{')));
  EXPECT_EQ(j["format"], "pdf");
  EXPECT_EQ(j["kind"], "trajectory");
  EXPECT_EQ(bytes(runFile), before) << "report modified the run file";
  EXPECT_EQ(fs::last_write_time(runFile), mtime);
  EXPECT_FALSE(fs::exists(runFile.string() + "-wal"));
  EXPECT_EQ(bytes(pdf).rfind("%PDF", 0), 0u);
  if (run("command -v pdftotext").status == 0) {
    const std::string text = run("pdftotext -enc UTF-8 " + pdf.string() + " -").out;
    EXPECT_NE(text.find("square-2mm"), std::string::npos);
    EXPECT_NE(text.find("Largest deviations"), std::string::npos);
  }
}

TEST(ReportCommand, HtmlAndCsvFormats) {
  const fs::path dir = tempDir();
  const fs::path html = dir / "r.html";
  ASSERT_EQ(mtp("report " + (kFixtures / "point_to_point.mtprun").string() + " --out " + html.string()).status, 0);
  const std::string h = bytes(html);
  EXPECT_NE(h.find("ISO 230-2"), std::string::npos);
  EXPECT_NE(h.find("<table>"), std::string::npos);

  const fs::path csv = dir / "r.csv";
  const Output o = mtp("report " + (kFixtures / "resolution.mtprun").string() + " --format csv --out " + csv.string());
  ASSERT_EQ(o.status, 0) << o.out;
  EXPECT_EQ(nlohmann::json::parse(o.out.substr(o.out.find('{')))["rows"], 100);
  const std::string c = bytes(csv);
  EXPECT_EQ(c.rfind("t [s],ready_t [s],ok [bool],x [px]", 0), 0u);
  EXPECT_EQ(std::count(c.begin(), c.end(), '\n'), 101);
}

TEST(ReportCommand, RejectsDamagedRunsAndBadOptions) {
  const fs::path dir = tempDir();
  const fs::path junk = dir / "junk.mtprun";
  std::ofstream(junk) << std::string(5000, 'q');
  const Output a = mtp("report " + junk.string() + " --format pdf --out " + (dir / "x.pdf").string());
  EXPECT_EQ(a.status, 2);
  EXPECT_NE(a.out.find("not an MTP run file"), std::string::npos) << a.out;
  EXPECT_FALSE(fs::exists(dir / "x.pdf"));

  const Output b = mtp("report " + (kFixtures / "trajectory.mtprun").string() + " --out " + (dir / "x.txt").string());
  EXPECT_EQ(b.status, 2);
  EXPECT_NE(b.out.find("--format"), std::string::npos) << b.out;

  const Output c = mtp("report " + (kFixtures / "trajectory.mtprun").string() + " --format docx --out x");
  EXPECT_EQ(c.status, 2);
}
