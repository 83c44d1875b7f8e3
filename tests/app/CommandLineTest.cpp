// The `mtp` command line as a whole, and the output rule across commands: unknown commands are
// errors, one line per `estimate` input whatever it is, --run-file / report --out refuse an existing
// file unless --overwrite, reports are written whole or not at all, hostile JSON gets a message.
#include <gtest/gtest.h>
#include <unistd.h>

#include "CliRun.h"

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "mtp/io/Setup.h"

namespace fs = std::filesystem;
using cli_test::Output;

namespace {

fs::path freshDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("mtp-cli-" + name + "-" + std::to_string(getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

const fs::path kFixtures = fs::path(MTP_SOURCE_DIR) / "tests/fixtures/runs";

}  // namespace

TEST(CommandLine, AnUnknownCommandIsAnErrorEvenWithHelp) {
  for (const char* args : {"unknown-command --help", "unknown-command", "--help nonsense"}) {
    const Output o = cli_test::runMtpSplit(args);
    EXPECT_EQ(o.status, 2) << args << ": " << o.out << o.err;
    EXPECT_NE(o.err.find("unknown command"), std::string::npos) << o.err;
    EXPECT_NE(o.err.find("simulate"), std::string::npos) << "lists the commands: " << o.err;
  }
  EXPECT_EQ(cli_test::runMtpSplit("--help").status, 0);
  EXPECT_EQ(cli_test::runMtpSplit("simulate --help").status, 0);
}

TEST(CommandLine, EstimateGivesEveryInputItsLineADirectoryIncluded) {
  const fs::path d = freshDir("estimate");
  const fs::path img = d / "frame.png";
  std::ofstream(img) << "not an image";
  const fs::path folder = d / "folder";
  fs::create_directories(folder);
  const Output o = cli_test::runMtpSplit("estimate " + img.string() + " " + folder.string() + " " + img.string());
  EXPECT_EQ(o.status, 0) << o.err;
  std::vector<nlohmann::json> lines;
  std::istringstream in(o.out);
  for (std::string l; std::getline(in, l);)
    if (!l.empty()) lines.push_back(nlohmann::json::parse(l));
  ASSERT_EQ(lines.size(), 3u) << o.out << o.err;
  EXPECT_EQ(lines[0]["file"], img.string());
  EXPECT_FALSE(lines[1]["ok"].get<bool>());
  EXPECT_EQ(lines[1]["file"], folder.string());
  EXPECT_NE(lines[1]["message"].get<std::string>().find("directory"), std::string::npos) << lines[1].dump();
  EXPECT_EQ(lines[2]["file"], img.string()) << "the rest is processed";
}

TEST(CommandLine, CalibrateRunFileFollowsTheOutputRuleAndRepeatsMustBePositive) {
  const fs::path d = freshDir("calibrate");
  const fs::path run = d / "friction.mtprun";
  std::ofstream(run) << "precious";
  Output o = cli_test::runMtpSplit("calibrate friction --simulate --repeats 1 --run-file " + run.string());
  EXPECT_EQ(o.status, 2) << o.err;
  EXPECT_NE(o.err.find(run.string()), std::string::npos) << o.err;
  EXPECT_EQ(slurp(run), "precious");
  o = cli_test::runMtpSplit("calibrate friction --simulate --repeats 1 --overwrite --run-file " + run.string());
  EXPECT_EQ(o.status, 0) << o.err;
  EXPECT_EQ(cli_test::runMtp("run-info " + run.string(), "2>/dev/null").last["status"], "success");
  o = cli_test::runMtpSplit("calibrate friction --simulate --repeats 0");
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.err.find("--repeats"), std::string::npos) << o.err;
  EXPECT_LT(o.err.size(), 300u) << o.err;
}

TEST(CommandLine, ReportFollowsTheOutputRuleAndIsWrittenWholeOrNotAtAll) {
  const fs::path d = freshDir("report");
  const fs::path html = d / "REPORT.HTML";
  ASSERT_EQ(cli_test::runMtp("report " + (kFixtures / "trajectory.mtprun").string() + " --out " + html.string(),
                             ">/dev/null 2>&1")
                .status,
            0)
      << "upper-case extensions are recognised";
  const std::string first = slurp(html);
  ASSERT_FALSE(first.empty());
  Output o = cli_test::runMtpSplit("report " + (kFixtures / "trajectory.mtprun").string() + " --out " + html.string());
  EXPECT_EQ(o.status, 2) << o.err;
  EXPECT_NE(o.err.find("--overwrite"), std::string::npos) << o.err;

  // Under a file-size limit (as on a full disk) every format fails with the reason and leaves the
  // previous file as it was, not a truncated one.
  for (const char* fmt : {"csv", "html", "pdf"}) {
    const fs::path out = d / (std::string("limited.") + fmt);
    std::ofstream(out) << "previous";
    o = cli_test::runShell("ulimit -f 16; " + std::string(MTP_CLI) + " report " +
                           (kFixtures / "trajectory.mtprun").string() + " --overwrite --out " + out.string() + " 2>&1");
    EXPECT_EQ(o.status, 1) << fmt << ": " << o.out;
    EXPECT_NE(o.out.find(out.string()), std::string::npos) << o.out;
    EXPECT_EQ(slurp(out), "previous") << fmt;
  }
  for (const auto& e : fs::directory_iterator(d))
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
}

TEST(CommandLine, DeeplyNestedJsonGetsAMessageNotACrash) {
  const fs::path d = freshDir("nested");
  const fs::path profile = d / "nested.json";
  // A valid profile with one unknown key nested 100 000 deep (unknown keys are kept, so they were
  // copied and printed recursively: SIGSEGV).
  std::string text = mtp::defaultSetup().document.dump();
  text.pop_back();
  std::ofstream(profile) << text << ", \"extra\": " << std::string(100000, '[') << std::string(100000, ']') << "}";
  for (const std::string& cmd :
       {"check-setup " + profile.string(), "simulate --path line --profile " + profile.string()}) {
    const Output o = cli_test::runMtpSplit(cmd);
    EXPECT_EQ(o.status, 2) << cmd << ": " << o.err;
    EXPECT_NE(o.err.find("deeper than"), std::string::npos) << o.err;
    EXPECT_NE(o.err.find("nested.json"), std::string::npos) << o.err;
  }
}
