// `mtp stats` as a child process: static resolution and displacement series of chapter 4, and
// their run files (--out) read back by `mtp run-info` and `mtp report`.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "CliRun.h"
#include "mtp/io/RunFileReader.h"

namespace {

cli_test::Output run(const std::string& args) { return cli_test::runMtp(args, "2>/dev/null"); }

/// A folder of this test process (ctest runs tests in parallel), removed at the end of the test.
struct TempDir {
  std::filesystem::path path;
  explicit TempDir(const std::string& name)
      : path(std::filesystem::temp_directory_path() / ("mtp-stats-test-" + std::to_string(::getpid()) + "-" + name)) {
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
  std::string operator/(const std::string& f) const { return (path / f).string(); }
};

std::string slurp(const std::string& file) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Column `header` of a CSV written by `mtp report --format csv` (numbers; empty cells skipped).
std::vector<double> csvColumn(const std::string& csv, const std::string& header) {
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> cols;
  std::stringstream hs(line);
  for (std::string c; std::getline(hs, c, ',');) cols.push_back(c);
  const auto it = std::find(cols.begin(), cols.end(), header);
  EXPECT_NE(it, cols.end()) << header << " in " << line;
  const std::size_t k = static_cast<std::size_t>(it - cols.begin());
  std::vector<double> v;
  while (std::getline(in, line)) {
    std::stringstream ls(line);
    std::string cell;
    for (std::size_t i = 0; i <= k && std::getline(ls, cell, ','); ++i) {
    }
    if (!cell.empty()) v.push_back(std::stod(cell));
  }
  return v;
}

double sampleStd(const std::vector<double>& v) {
  double m = 0, s = 0;
  for (double x : v) m += x;
  m /= static_cast<double>(v.size());
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / static_cast<double>(v.size() - 1));
}

const std::filesystem::path kSeries = std::filesystem::path(MTP_SHARED_DIR) / "data/estimation/series";

std::string twoDigits(int k) {
  const char b[3] = {static_cast<char>('0' + k / 10 % 10), static_cast<char>('0' + k % 10), 0};
  return std::string(b);
}

std::string frames(const std::string& prefix, int steps) {
  std::string s;
  for (int k = 0; k < steps; ++k)
    for (int j = 0; j < 5; ++j) {
      const std::filesystem::path f = kSeries / (prefix + twoDigits(k) + "_" + twoDigits(j) + ".png");
      s += " ";
      s += f.string();
    }
  return s;
}

TEST(StatsCommand, StaticSampleGivesSixSigmaAndNormalPlot) {
  if (!std::filesystem::exists(kSeries)) GTEST_SKIP() << "no shared data";
  const cli_test::Output r = run("stats --setup " + (kSeries / "setup.json").string() + frames("x", 1));
  ASSERT_EQ(r.status, 0) << r.out;
  const auto& j = r.last;
  EXPECT_EQ(j["ok"], 5);
  for (const char* k : {"x_um", "y_um", "theta_rad"}) {
    ASSERT_TRUE(j.contains(k));
    EXPECT_NEAR(j[k]["r6"].get<double>(), 6 * j[k]["std"].get<double>(), 1e-12);
    EXPECT_TRUE(j[k].contains("normal_plot_r"));
    EXPECT_GT(j[k]["reported_sigma"].get<double>(), 0.0) << k;  // the estimator's own per-frame σ
  }
  EXPECT_LT(j["x_um"]["r6"].get<double>(), 2.0);  // dissertation: 0.93 µm
}

TEST(StatsCommand, DisplacementSeriesRegression) {
  if (!std::filesystem::exists(kSeries)) GTEST_SKIP() << "no shared data";
  const cli_test::Output r = run("stats --series x --per-step 5" + frames("x", 10));
  ASSERT_EQ(r.status, 0) << r.out;
  const auto& j = r.last;
  EXPECT_EQ(j["steps"].size(), 10u);
  for (const auto& st : j["steps"]) EXPECT_GT(st["reported_sigma_um"].get<double>(), 0.0);
  EXPECT_NEAR(j["slope"].get<double>(), 1.0, 0.005);
  EXPECT_GT(j["r"].get<double>(), 0.9999);
  EXPECT_LT(j["max_dev_um"].get<double>(), 1.0);
  EXPECT_EQ(j["step_um"], 98.0);
  EXPECT_EQ(run("stats --series x" + frames("x", 2)).status, 2);  // --per-step missing
}

TEST(StatsCommand, StaticSampleIsRecordedForRunInfoAndReport) {
  if (!std::filesystem::exists(kSeries)) GTEST_SKIP() << "no shared data";
  const TempDir dir("static");
  const std::string runFile = dir / "resolution.mtprun";
  const cli_test::Output r =
      run("stats --setup " + (kSeries / "setup.json").string() + frames("x", 1) + " --out " + runFile);
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_EQ(r.last["run_file"], runFile);

  const cli_test::Output info = run("run-info " + runFile);
  ASSERT_EQ(info.status, 0) << info.out;
  EXPECT_EQ(info.last["status"], "success");
  EXPECT_EQ(info.last["kind"], "resolution");
  EXPECT_EQ(info.last["frames"], 5);
  EXPECT_EQ(info.last["samples"], 0);
  EXPECT_EQ(info.last["path"], "resolution-5");
  EXPECT_EQ(info.last["protocol"], "offline frames");
  EXPECT_FALSE(info.last["stop"].is_null());

  // Every frame record carries the estimator's own σ and covariance (run-file schema 3): the RMS
  // of the records' σ is the printed reported σ.
  auto reader = mtp::RunFileReader::open(runFile);
  ASSERT_TRUE(reader.ok()) << reader.error().message;
  const auto records = reader->frames();
  ASSERT_TRUE(records.ok()) << records.error().message;
  ASSERT_EQ(records->size(), 5u);
  double sx2 = 0, st2 = 0;
  for (const mtp::FrameRecord& f : *records) {
    ASSERT_TRUE(f.ok);
    EXPECT_GT(f.sigma_x_um, 0);
    EXPECT_GT(f.sigma_y_um, 0);
    EXPECT_GT(f.cov_px[0], 0);
    EXPECT_GT(f.cov_px[5], 0);
    sx2 += f.sigma_x_um * f.sigma_x_um;
    st2 += f.sigma_theta_rad * f.sigma_theta_rad;
  }
  EXPECT_NEAR(std::sqrt(sx2 / 5), r.last["x_um"]["reported_sigma"].get<double>(), 1e-12);
  EXPECT_NEAR(std::sqrt(st2 / 5), r.last["theta_rad"]["reported_sigma"].get<double>(), 1e-15);

  // The per-frame estimates are the statistics' sample: σ of the CSV's x column is the printed σ.
  const std::string csv = dir / "frames.csv";
  const cli_test::Output rep = run("report " + runFile + " --format csv --out " + csv);
  ASSERT_EQ(rep.status, 0) << rep.out;
  EXPECT_EQ(rep.last["rows"], 5);
  const std::string text = slurp(csv);
  const std::vector<double> xs = csvColumn(text, "x [µm]"), ys = csvColumn(text, "y [µm]");
  ASSERT_EQ(xs.size(), 5u);
  EXPECT_NEAR(sampleStd(xs), r.last["x_um"]["std"].get<double>(), 1e-9);
  EXPECT_NEAR(sampleStd(ys), r.last["y_um"]["std"].get<double>(), 1e-9);
  EXPECT_NEAR(sampleStd(csvColumn(text, "theta [rad]")), r.last["theta_rad"]["std"].get<double>(), 1e-12);

  // The resolution report (Table 4.5) renders from it.
  const std::string html = dir / "report.html";
  const cli_test::Output page = run("report " + runFile + " --format html --out " + html);
  ASSERT_EQ(page.status, 0) << page.out;
  const std::string h = slurp(html);
  EXPECT_NE(h.find("Resolution test report"), std::string::npos);
  EXPECT_NE(h.find("Table 4.5"), std::string::npos);
  EXPECT_NE(h.find("5 valid frames, 0 failed"), std::string::npos);
  EXPECT_NE(h.find("σ reported per frame by the estimator (RMS): X "), std::string::npos);

  // An existing run file is not replaced unless asked.
  EXPECT_EQ(run("stats --setup " + (kSeries / "setup.json").string() + frames("x", 1) + " --out " + runFile).status, 2);
  EXPECT_EQ(
      run("stats --setup " + (kSeries / "setup.json").string() + frames("x", 1) + " --out " + runFile + " --overwrite")
          .status,
      0);
}

TEST(StatsCommand, DisplacementSeriesIsRecordedWithItsSteps) {
  if (!std::filesystem::exists(kSeries)) GTEST_SKIP() << "no shared data";
  const TempDir dir("series");
  const std::string runFile = dir / "displacement.mtprun";
  const cli_test::Output r = run("stats --series x --per-step 5" + frames("x", 10) + " --out " + runFile);
  ASSERT_EQ(r.status, 0) << r.out;
  const cli_test::Output info = run("run-info " + runFile);
  EXPECT_EQ(info.last["kind"], "displacement");
  EXPECT_EQ(info.last["frames"], 50);
  EXPECT_EQ(info.last["targets"], 10);
  EXPECT_EQ(info.last["path"], "displacement-x-10x5");

  const std::string csv = dir / "targets.csv";
  const cli_test::Output rep = run("report " + runFile + " --format csv --table targets --out " + csv);
  ASSERT_EQ(rep.status, 0) << rep.out;
  const std::vector<double> known = csvColumn(slurp(csv), "x [µm]");
  ASSERT_EQ(known.size(), 10u);
  EXPECT_DOUBLE_EQ(std::abs(known[9] - known[0]), 9 * 98.0);

  // The displacement report (Table 4.2, Fig 4.13) finds the ten steps and the regression.
  const std::string html = dir / "report.html";
  ASSERT_EQ(run("report " + runFile + " --format html --out " + html).status, 0);
  const std::string h = slurp(html);
  EXPECT_NE(h.find("Displacement test along LCD X"), std::string::npos);
  EXPECT_NE(h.find("Table 4.2"), std::string::npos);
  EXPECT_NE(h.find("Regression of measured on known displacement"), std::string::npos);
  EXPECT_NE(h.find("σ reported per frame by the estimator (RMS per step) [µm]: "), std::string::npos);
  // The frames are rendered (their ground truth NAME.json beside each): a simulation.
  EXPECT_NE(h.find("<td>Simulation</td><td>yes</td>"), std::string::npos);
}

TEST(StatsCommand, FramesWithoutTheirGroundTruthAreNotClaimedSimulated) {
  if (!std::filesystem::exists(kSeries)) GTEST_SKIP() << "no shared data";
  const TempDir dir("camera");
  std::string args;
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 5; ++j) {
      const std::string name = "x" + twoDigits(k) + "_" + twoDigits(j) + ".png";
      std::filesystem::copy_file(kSeries / name, dir / name);  // the PNG only, not its NAME.json
      args += " " + (dir / name);
    }
  const std::string runFile = dir / "displacement.mtprun";
  ASSERT_EQ(run("stats --series x --per-step 5" + args + " --out " + runFile).status, 0);
  const std::string html = dir / "report.html";
  ASSERT_EQ(run("report " + runFile + " --format html --out " + html).status, 0);
  EXPECT_NE(slurp(html).find("<td>Simulation</td><td>no</td>"), std::string::npos);
}

TEST(StatsCommand, FailedTestIsRecordedAsFailed) {
  const TempDir dir("failed");
  const std::string runFile = dir / "bad.mtprun";
  const std::string junk = dir / "junk.png";
  std::ofstream(junk) << "not an image";
  const cli_test::Output r = run("stats " + junk + " " + junk + " --out " + runFile);
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_EQ(r.last["error"], "too_few_estimates");
  const cli_test::Output info = run("run-info " + runFile);
  ASSERT_EQ(info.status, 0) << info.out;
  EXPECT_EQ(info.last["status"], "failed");
  EXPECT_EQ(info.last["frames"], 2);
  EXPECT_NE(info.last["reason"].get<std::string>().find("too_few_estimates"), std::string::npos);
}

}  // namespace
