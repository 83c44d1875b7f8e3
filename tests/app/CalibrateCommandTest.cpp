// `mtp calibrate`: the headless calibrations on the simulated truth; --save writes a calibration
// record into the profile and --restore brings the previous one back; usage errors exit 2.
#include <gtest/gtest.h>

#include <unistd.h>
#include "CliRun.h"

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

using cli_test::Output;

namespace {

Output runMtp(const std::string& args) { return cli_test::runMtp(args, "2>/dev/null"); }

std::filesystem::path tempProfile(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("mtp-calibrate-test-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto file = dir / name;
  std::filesystem::copy_file(std::filesystem::path(MTP_SOURCE_DIR) / "resources/profiles/default.json", file,
                             std::filesystem::copy_options::overwrite_existing);
  return file;
}

nlohmann::json readJson(const std::filesystem::path& f) {
  std::ifstream in(f);
  return nlohmann::json::parse(in);
}

}  // namespace

TEST(CalibrateCommand, MagnificationFindsTheSimulatedTruth) {
  const Output o = runMtp("calibrate magnification --simulate --seed 3 --frames 20 --truth-inv-magnification 7.9");
  ASSERT_EQ(o.status, 0) << o.out;
  ASSERT_TRUE(o.last.is_object()) << o.out;
  EXPECT_NEAR(o.last.at("inv_magnification").get<double>() / 7.9, 1.0, 1e-3);
  EXPECT_TRUE(o.last.at("lcd_pitch_v_um").is_number());
  EXPECT_TRUE(o.last.at("sigma_rel").is_number());
  EXPECT_EQ(o.last.at("frames").get<int>(), 20);
}

TEST(CalibrateCommand, FrictionReportsAllFourDirections) {
  const Output o = runMtp("calibrate friction --simulate --repeats 2 --truth-breakaway-v 1.5");
  ASSERT_EQ(o.status, 0) << o.out;
  for (const char* k : {"x+", "x-", "y+", "y-"}) {
    EXPECT_NEAR(o.last.at("threshold_v").at(k).get<double>() / 1.5, 1.0, 0.05) << k;
    EXPECT_TRUE(o.last.at("sigma_v").at(k).is_number()) << k;
  }
}

TEST(CalibrateCommand, SysidSaveWritesARecordAndRestoreUndoesIt) {
  const auto profile = tempProfile("sysid.json");
  const Output o = runMtp("calibrate sysid --simulate --profile " + profile.string() + " --save");
  ASSERT_EQ(o.status, 0) << o.out;
  for (const char* k : {"a1", "a2", "b0", "fit_percent"}) EXPECT_TRUE(o.last.at(k).is_number()) << k;
  EXPECT_NEAR(o.last.at("a1").get<double>() / -1.91913, 1.0, 0.01);
  EXPECT_NEAR(o.last.at("b0").get<double>() / 0.000892098, 1.0, 0.01);
  const std::string id = o.last.at("calibration_id").get<std::string>();
  const auto doc = readJson(profile);
  EXPECT_EQ(doc.at("schema_version").get<int>(), 2);
  EXPECT_EQ(doc.at("calibrations").at("active").at("sysid").get<std::string>(), id);
  EXPECT_TRUE(doc.at("stage").at("x").at("arx").at("a1").is_number());
  const auto& rec = doc.at("calibrations").at("history").at(0);
  EXPECT_FALSE(rec.at("date_utc").get<std::string>().empty());
  EXPECT_TRUE(rec.at("figures").at("fit_percent").is_number());

  const Output r = runMtp("calibrate --restore sysid --profile " + profile.string());
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_EQ(r.last.at("withdrawn_id").get<std::string>(), id);
  const auto back = readJson(profile);
  EXPECT_FALSE(back.contains("stage") && back["stage"].contains("x") && back["stage"]["x"].contains("arx"));
  EXPECT_TRUE(back.at("calibrations").at("active").empty());
  std::filesystem::remove_all(profile.parent_path());
}

TEST(CalibrateCommand, UsageAndProfileErrorsExitTwo) {
  EXPECT_EQ(runMtp("calibrate magnification").status, 2) << "needs --simulate";
  EXPECT_EQ(runMtp("calibrate wobble --simulate").status, 2);
  EXPECT_EQ(runMtp("calibrate friction --simulate --save").status, 2) << "--save needs --profile";
  const auto profile = tempProfile("newer.json");
  auto doc = readJson(profile);
  doc["schema_version"] = 99;
  std::ofstream(profile) << doc.dump();
  const std::string cmd =
      std::string(MTP_CLI) + " calibrate magnification --simulate --profile " + profile.string() + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  ASSERT_NE(p, nullptr);
  std::string all;
  std::array<char, 1024> buf{};
  std::size_t n = 0;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) all.append(buf.data(), n);
  const int st = pclose(p);
  EXPECT_EQ(WEXITSTATUS(st), 2);
  EXPECT_NE(all.find("newer"), std::string::npos) << all;
  std::filesystem::remove_all(profile.parent_path());
}

TEST(CalibrateCommand, RunFileRecordsTheSession) {
  const auto dir = std::filesystem::temp_directory_path() / ("mtp-calibrate-run-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string file = (dir / "friction.mtprun").string();
  const Output o = runMtp("calibrate friction --simulate --repeats 1 --truth-breakaway-v 1.5 --run-file " + file);
  ASSERT_EQ(o.status, 0) << o.out;
  EXPECT_EQ(o.last.at("run_file"), file);
  const Output info = runMtp("run-info " + file);
  ASSERT_EQ(info.status, 0) << info.out;
  EXPECT_EQ(info.last.at("status"), "success");
  EXPECT_EQ(info.last.at("kind"), "calibration");
  EXPECT_EQ(info.last.at("path"), "friction");
  // The events carry the phases and the result; the parameters the headline numbers.
  const std::string csv = (dir / "events.csv").string();
  ASSERT_EQ(runMtp("report " + file + " --format csv --table events --out " + csv).status, 0);
  std::ifstream in(csv);
  std::stringstream s;
  s << in.rdbuf();
  EXPECT_NE(s.str().find("calibration_result"), std::string::npos);
  EXPECT_NE(s.str().find(",phase,"), std::string::npos);
  const std::string html = (dir / "report.html").string();
  ASSERT_EQ(runMtp("report " + file + " --format html --out " + html).status, 0);
  std::ifstream hin(html);
  std::stringstream h;
  h << hin.rdbuf();
  EXPECT_NE(h.str().find("proposed_threshold_v"), std::string::npos) << "the result is in the run parameters";
  std::error_code ec;
  std::filesystem::remove_all(dir, ec);
}
