// CSV export of the fixture run files; C-locale number formatting of reports.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <sstream>

#include "mtp/io/IoErrc.h"
#include "mtp/io/RunCsv.h"
#include "mtp/io/RunFileWriter.h"
#include "mtp/io/RunReport.h"

namespace fs = std::filesystem;
using namespace mtp;

namespace {

RunFileReader fixture(const std::string& name) {
  auto r = RunFileReader::open(fs::path(MTP_SOURCE_DIR) / "tests/fixtures/runs" / name);
  EXPECT_TRUE(r.ok()) << name;
  return std::move(*r);
}

// The CSV table `table` of the run file at `path`, split into cells (a trailing comma is an
// empty last cell); the header first.
std::vector<std::vector<std::string>> csvRows(const fs::path& path, RunCsvTable table) {
  std::vector<std::vector<std::string>> rows;
  auto run = RunFileReader::open(path);
  EXPECT_TRUE(run.ok());
  if (!run.ok()) return rows;
  std::ostringstream out;
  EXPECT_TRUE(writeRunCsv(*run, table, out).ok());
  std::istringstream in(out.str());
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> c;
    std::stringstream ss(line);
    for (std::string x; std::getline(ss, x, ',');) c.push_back(x);
    if (!line.empty() && line.back() == ',') c.emplace_back();
    rows.push_back(std::move(c));
  }
  return rows;
}

}  // namespace

TEST(RunCsv, NumbersAreCLocale) {
  EXPECT_EQ(formatFixed(-0.0001, 2), "0.00");
  EXPECT_EQ(formatFixed(1234.5678, 2), "1234.57");
  EXPECT_EQ(formatFixed(std::nan(""), 2), "n/a");
  EXPECT_EQ(formatExact(0.1), "0.1");
}

TEST(RunCsv, HeadersCarryUnitsAndRowsRoundTrip) {
  auto run = fixture("trajectory.mtprun");
  std::ostringstream out;
  auto rows = writeRunCsv(run, RunCsvTable::Auto, out);
  ASSERT_TRUE(rows.ok());
  EXPECT_EQ(*rows, 2201);
  std::istringstream in(out.str());
  std::string header, first;
  std::getline(in, header);
  std::getline(in, first);
  std::stringstream hs(header);
  std::string col;
  int cols = 0;
  while (std::getline(hs, col, ',')) {
    ++cols;
    EXPECT_NE(col.find('['), std::string::npos) << "unit missing in header '" << col << "'";
  }
  EXPECT_EQ(cols, 24);
  EXPECT_EQ(first.rfind("0,", 0), 0u);
  const auto ticks = *run.ticks();
  std::stringstream fs(first);
  std::getline(fs, col, ',');
  std::getline(fs, col, ',');
  EXPECT_EQ(std::stod(col), ticks[0].x.desired_um);

  std::ostringstream frames;
  auto fr = writeRunCsv(fixture("resolution.mtprun"), RunCsvTable::Auto, frames);
  ASSERT_TRUE(fr.ok());
  EXPECT_EQ(*fr, 100);
  EXPECT_EQ(frames.str().rfind("t [s],ready_t [s],ok [bool]", 0), 0u);
}

TEST(RunCsv, TextCellsCannotStartAFormula) {
  EXPECT_EQ(csvTextCell("=HYPERLINK(\"http://x\")"), "\"'=HYPERLINK(\"\"http://x\"\")\"");
  EXPECT_EQ(csvTextCell("+cmd|' /C calc'!A0"), "'+cmd|' /C calc'!A0");
  EXPECT_EQ(csvTextCell("-2+3"), "'-2+3");
  EXPECT_EQ(csvTextCell("@SUM(A1:A9)"), "'@SUM(A1:A9)");
  EXPECT_EQ(csvTextCell("\tx"), "'\tx");
  EXPECT_EQ(csvTextCell("-1.5"), "-1.5") << "a plain number stays a number";
  EXPECT_EQ(csvTextCell("+2e-3"), "+2e-3");
  EXPECT_EQ(csvTextCell("phase"), "phase");
  EXPECT_EQ(csvTextCell("a,b"), "\"a,b\"");

  // Through a run file's events, as `mtp report --format csv --table events` writes them.
  const fs::path path = fs::temp_directory_path() / ("mtp-runcsv-formula-" + std::to_string(::getpid()) + ".mtprun");
  fs::remove(path);
  auto w = RunFileWriter::open(path, RunProvenance{});
  ASSERT_TRUE(w.ok()) << w.error().message;
  (*w)->appendEvent(0.5, "=cmd", "@evil");
  ASSERT_TRUE((*w)->finish(RunStatus::Success).ok());
  auto run = RunFileReader::open(path);
  ASSERT_TRUE(run.ok());
  std::ostringstream out;
  ASSERT_TRUE(writeRunCsv(*run, RunCsvTable::Events, out).ok());
  EXPECT_NE(out.str().find("0.5,'=cmd,'@evil"), std::string::npos) << out.str();
  fs::remove(path);
}

TEST(RunCsv, TicksCarryThePredictorErrorOrAnEmptyCell) {
  const fs::path path = fs::temp_directory_path() / ("mtp-runcsv-ebar-" + std::to_string(::getpid()) + ".mtprun");
  fs::remove(path);
  auto w = RunFileWriter::open(path, RunProvenance{});
  ASSERT_TRUE(w.ok()) << w.error().message;
  TickRecord a;
  a.t_s = 0.001;
  a.x.predictor_error_um = 0.25;
  a.y.predictor_error_um = -0.125;
  TickRecord b = a;
  b.t_s = 0.002;
  b.x.predictor_error_um = b.y.predictor_error_um = kRunNotAvailable;  // not computed
  (*w)->appendTick(a);
  (*w)->appendTick(b);
  ASSERT_TRUE((*w)->finish(RunStatus::Success).ok());
  const auto rows = csvRows(path, RunCsvTable::Ticks);
  ASSERT_EQ(rows.size(), 3u);
  const auto &h = rows[0], &r1 = rows[1], &r2 = rows[2];
  const auto ix = std::find(h.begin(), h.end(), "x_predictor_error [µm]") - h.begin();
  const auto iy = std::find(h.begin(), h.end(), "y_predictor_error [µm]") - h.begin();
  ASSERT_LT(ix, static_cast<long>(h.size()));
  ASSERT_LT(iy, static_cast<long>(h.size()));
  EXPECT_EQ(r1.at(static_cast<std::size_t>(ix)), "0.25");
  EXPECT_EQ(r1.at(static_cast<std::size_t>(iy)), "-0.125");
  EXPECT_EQ(r2.at(static_cast<std::size_t>(ix)), "") << "not computed: empty, never 0";
  EXPECT_EQ(r2.size(), h.size());
  fs::remove(path);
}

TEST(RunCsv, FramesCarryTheEstimatorsSigmaAndCovarianceOrEmptyCells) {
  const fs::path path = fs::temp_directory_path() / ("mtp-runcsv-sigma-" + std::to_string(::getpid()) + ".mtprun");
  fs::remove(path);
  auto w = RunFileWriter::open(path, RunProvenance{});
  ASSERT_TRUE(w.ok()) << w.error().message;
  FrameRecord a;
  a.t_s = 0.1;
  a.ok = true;
  a.sigma_x_um = 0.05;
  a.sigma_y_um = 0.0625;
  a.sigma_theta_rad = 2.5e-6;
  a.cov_px = {1e-4, -2e-6, 3e-9, 1.5e-4, -4e-9, 6.25e-12};
  FrameRecord b;  // no covariance recorded
  b.t_s = 0.2;
  b.ok = false;
  b.error = "no_target";
  (*w)->appendFrame(a);
  (*w)->appendFrame(b);
  ASSERT_TRUE((*w)->finish(RunStatus::Success).ok());
  const auto rows = csvRows(path, RunCsvTable::Frames);
  ASSERT_EQ(rows.size(), 3u);
  const auto &h = rows[0], &r1 = rows[1], &r2 = rows[2];
  ASSERT_EQ(r1.size(), h.size());
  ASSERT_EQ(r2.size(), h.size());
  auto at = [&](const std::vector<std::string>& row, const std::string& name) {
    const auto i = std::find(h.begin(), h.end(), name) - h.begin();
    EXPECT_LT(i, static_cast<long>(h.size())) << name;
    return i < static_cast<long>(h.size()) ? row.at(static_cast<std::size_t>(i)) : std::string("?");
  };
  EXPECT_EQ(h.at(11), "error [code]") << "the older columns keep their places";
  EXPECT_EQ(at(r1, "sigma_x [µm]"), "0.05");
  EXPECT_EQ(at(r1, "sigma_y [µm]"), "0.0625");
  EXPECT_EQ(at(r1, "sigma_theta [rad]"), "2.5e-06");
  EXPECT_EQ(at(r1, "cov_xy [px²]"), "-2e-06");
  EXPECT_EQ(at(r1, "cov_thetatheta [rad²]"), "6.25e-12");
  EXPECT_EQ(at(r2, "sigma_x [µm]"), "") << "not recorded: empty, never 0";
  EXPECT_EQ(at(r2, "cov_xx [px²]"), "");
  fs::remove(path);
}

TEST(RunCsv, AFailedStreamIsAnError) {
  auto run = fixture("resolution.mtprun");
  std::ostringstream out;
  out.setstate(std::ios::badbit);  // as after a write error (disk full)
  auto rows = writeRunCsv(run, RunCsvTable::Auto, out);
  ASSERT_FALSE(rows.ok());
  EXPECT_EQ(rows.error().code, IoErrc::OutputWrite);
}
