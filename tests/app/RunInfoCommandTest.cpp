// `mtp run-info`: one JSON object per run file; clear errors for damaged or foreign files.
#include <gtest/gtest.h>

#include <unistd.h>
#include "CliRun.h"

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "mtp/io/RunFileWriter.h"

namespace fs = std::filesystem;

using cli_test::Output;
using cli_test::runMtp;

namespace {

fs::path tempDir() {
  const fs::path d = fs::temp_directory_path() / ("mtp-runinfo-test-" + std::to_string(getpid()));
  fs::create_directories(d);
  return d;
}

}  // namespace

TEST(RunInfoCommand, PrintsStatusCountsAndProvenance) {
  const fs::path run = tempDir() / "info.mtprun";
  fs::remove(run);
  mtp::RunProvenance p;
  p.kind = "trajectory";
  p.protocol = "hybrid";
  p.path_name = "square-2mm";
  auto w = mtp::RunFileWriter::open(run, p);
  ASSERT_TRUE(w.ok());
  for (int i = 0; i < 123; ++i) {
    mtp::TickRecord t;
    t.t_s = i * 1e-3;
    (*w)->appendTick(t);
  }
  for (int i = 0; i < 4; ++i) {
    mtp::FrameRecord f;
    f.t_s = i * 0.03;
    f.ok = true;
    (*w)->appendFrame(f);
  }
  ASSERT_TRUE((*w)->finish(mtp::RunStatus::Failed, "following error on X").ok());
  const std::string uuid = (*w)->provenance().uuid;

  const Output o = runMtp("run-info " + run.string());
  ASSERT_EQ(o.status, 0) << o.out;
  const auto j = nlohmann::json::parse(o.out);
  EXPECT_EQ(j["status"], "failed");
  EXPECT_EQ(j["reason"], "following error on X");
  EXPECT_EQ(j["samples"], 123);
  EXPECT_EQ(j["frames"], 4);
  EXPECT_EQ(j["path"], "square-2mm");
  EXPECT_EQ(j["protocol"], "hybrid");
  EXPECT_EQ(j["uuid"], uuid);
  EXPECT_EQ(j["file"], run.string());
  EXPECT_TRUE(j["start"].is_string());
  EXPECT_TRUE(j["stop"].is_string());
  EXPECT_EQ(o.out.back(), '\n');
  EXPECT_EQ(std::count(o.out.begin(), o.out.end(), '\n'), 1) << "exactly one JSON line";
}

TEST(RunInfoCommand, ReadsFixtureRuns) {
  const fs::path dir = fs::path(MTP_SOURCE_DIR) / "tests/fixtures/runs";
  const Output o = runMtp("run-info " + (dir / "interrupted.mtprun").string());
  ASSERT_EQ(o.status, 0) << o.out;
  EXPECT_EQ(nlohmann::json::parse(o.out)["status"], "interrupted");
}

TEST(RunInfoCommand, RejectsDamagedAndForeignFiles) {
  const fs::path junk = tempDir() / "junk.mtprun";
  std::ofstream(junk) << std::string(3000, 'z');
  const Output a = runMtp("run-info " + junk.string());
  EXPECT_EQ(a.status, 2);
  EXPECT_NE(a.out.find("not an MTP run file"), std::string::npos) << a.out;
  EXPECT_NE(a.out.find("junk.mtprun"), std::string::npos) << a.out;

  const Output b = runMtp("run-info " + (tempDir() / "nope.mtprun").string());
  EXPECT_EQ(b.status, 2);
  EXPECT_NE(b.out.find("does not exist"), std::string::npos) << b.out;
}

#include <sstream>

#include "mtp/io/RunFileReader.h"

TEST(RunInfoCommand, SimulateRunReopensWithTheSameData) {
  const fs::path dir = tempDir();
  const fs::path run = dir / "sim.mtprun";
  const fs::path csv = dir / "sim.csv";
  fs::remove(run);
  // The virtual clock is deterministic: the same seed gives the same run in both outputs.
  const Output a = runMtp("simulate --path line --seed 3 --out " + run.string());
  ASSERT_EQ(a.status, 0) << a.out;
  const Output b = runMtp("simulate --path line --seed 3 --out " + csv.string());
  ASSERT_EQ(b.status, 0) << b.out;
  const auto summary = nlohmann::json::parse(a.out.substr(a.out.rfind('{', a.out.find("\"ticks\""))));
  auto reader = mtp::RunFileReader::open(run);
  ASSERT_TRUE(reader.ok()) << reader.error().message;
  EXPECT_EQ(reader->summary().status, mtp::RunStatus::Success);
  EXPECT_EQ(reader->summary().samples, summary["ticks"].get<std::int64_t>());
  EXPECT_EQ(reader->summary().frames, summary["frames"].get<std::int64_t>());
  EXPECT_EQ(reader->summary().path_name, "line");
  const auto ticks = *reader->ticks();
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);  // header
  std::size_t i = 0;
  auto near = [](double a, double b) { return std::abs(a - b) <= 1e-6 + 1e-8 * std::abs(b); };
  while (std::getline(in, line) && i < ticks.size()) {
    std::vector<double> v;
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, ',')) v.push_back(std::stod(c));
    ASSERT_GE(v.size(), 20u);
    const mtp::TickRecord& t = ticks[i];
    // CSV columns: t, desired x/y, ref x/y, model x/y, measured x/y, correction x/y, feedback x/y,
    // true x/y/θ, volt x/y, encoder x/y (9 significant digits).
    const double rec[] = {
        t.t_s,           t.x.desired_um,  t.y.desired_um,  t.x.reference_um,  t.y.reference_um,  t.x.model_um,
        t.y.model_um,    t.x.measured_um, t.y.measured_um, t.x.correction_um, t.y.correction_um, t.x.feedback_um,
        t.y.feedback_um, t.x.true_um,     t.y.true_um,     t.theta_true_rad,  t.x.voltage_v,     t.y.voltage_v,
        t.x.encoder_um,  t.y.encoder_um};
    for (std::size_t k = 0; k < 20; ++k) {
      ASSERT_TRUE(near(rec[k], v[k])) << "tick " << i << " column " << k << ": " << rec[k] << " vs " << v[k];
    }
    ++i;
  }
  EXPECT_EQ(i, ticks.size()) << "every tick of the CSV run is in the run file";
}
