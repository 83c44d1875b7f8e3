// `mtp run-info`: one JSON object per run file; clear errors for damaged or foreign files.
#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "mtp/io/RunFileWriter.h"

namespace fs = std::filesystem;

namespace {

struct Output {
  int status = -1;
  std::string out;
};

/// Runs `mtp ARGS` (stderr merged into the output).
Output runMtp(const std::string& args) {
  Output o;
  const std::string cmd = std::string(MTP_CLI) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return o;
  std::array<char, 4096> buf{};
  std::size_t n = 0;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) o.out.append(buf.data(), n);
  const int st = pclose(p);
  o.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return o;
}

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
