// `mtp calibrate`: the headless calibrations on the simulated truth; --save writes a calibration
// record into the profile and --restore brings the previous one back; usage errors exit 2.
// With --stage: every kind through `mtp stage-emulator --pty` (the device's stage and clock, the
// synthetic camera on its encoders), finding what the simulated bench finds.
#include <gtest/gtest.h>

#include <unistd.h>
#include "CliRun.h"
#include "StageEmulatorProcess.h"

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

namespace {

// `mtp calibrate ARGS --stage DEVICE` through a fresh `mtp stage-emulator --pty EMULATOR_ARGS`. The
// emulator's watchdog is lenient (50 periods): a loaded test machine stalls pty bytes for tens of
// ms. `emulatorLast`: the emulator's counters after SIGTERM.
Output calibrateThroughEmulator(const std::string& args, const std::string& emulatorArgs = "",
                                nlohmann::json* emulatorLast = nullptr) {
  cli_test::StageEmulatorProcess e("--pty --watchdog-periods 50 " + emulatorArgs);
  if (e.stage().empty()) return Output{};
  const Output o = runMtp("calibrate " + args + " --stage " + e.stage());
  const Output end = e.terminate();
  if (emulatorLast) *emulatorLast = end.last;
  return o;
}

void expectThroughTheLink(const Output& o) {
  ASSERT_TRUE(o.last.is_object()) << o.out;
  EXPECT_FALSE(o.last.value("simulated", true)) << o.out;
  EXPECT_NE(o.last.value("stage", "").find("StageLink device"), std::string::npos) << o.out;
  ASSERT_TRUE(o.last.contains("link")) << o.out;
  EXPECT_GT(o.last["link"].value("frames", 0), 100) << o.out;
  EXPECT_FALSE(o.last["link"].contains("link_error")) << o.out;
}

}  // namespace

TEST(CalibrateCommandStage, MagnificationThroughTheEmulatorFindsTheTruth) {
  const Output o = calibrateThroughEmulator("magnification --seed 3 --frames 20 --truth-inv-magnification 7.9");
  ASSERT_EQ(o.status, 0) << o.out;
  expectThroughTheLink(o);
  EXPECT_NEAR(o.last.at("inv_magnification").get<double>() / 7.9, 1.0, 1e-3) << o.out;
  EXPECT_EQ(o.last.at("frames").get<int>(), 20);
}

TEST(CalibrateCommandStage, CameraTargetThroughTheEmulatorRecommendsWhatTheSimulationDoes) {
  const Output sim = runMtp("calibrate camera-target --simulate");
  ASSERT_EQ(sim.status, 0) << sim.out;
  const Output o = calibrateThroughEmulator("camera-target");
  ASSERT_EQ(o.status, 0) << o.out;
  expectThroughTheLink(o);
  EXPECT_EQ(o.last.at("recommended_polarity"), sim.last.at("recommended_polarity")) << o.out;
}

TEST(CalibrateCommandStage, FrictionThroughTheEmulatorFindsTheDevicesBreakaway) {
  const Output o = calibrateThroughEmulator("friction --repeats 1", "--friction on --breakaway-v 0.3");
  ASSERT_EQ(o.status, 0) << o.out;
  expectThroughTheLink(o);
  for (const char* k : {"x+", "x-", "y+", "y-"})
    EXPECT_NEAR(o.last.at("threshold_v").at(k).get<double>() / 0.3, 1.0, 0.1) << k << ": " << o.out;
}

TEST(CalibrateCommandStage, CoaxialThroughTheEmulatorFindsTheAxisOffset) {
  const Output o = calibrateThroughEmulator("coaxial --angles 4 --truth-axis-offset-px 4 -2.5");
  ASSERT_EQ(o.status, 0) << o.out;
  expectThroughTheLink(o);
  EXPECT_NEAR(o.last.at("axis_offset_px")[0].get<double>(), 4.0, 0.1) << o.out;
  EXPECT_NEAR(o.last.at("axis_offset_px")[1].get<double>(), -2.5, 0.1) << o.out;
}

// The dissertation's chirp and its validation record take about a minute of device time: `ctest -L
// slow` (app_calibrate_sysid_stage) sets MTP_SLOW_TESTS=1.
TEST(CalibrateCommandStage, SysidThroughTheEmulatorIdentifiesTheDevicesPlant) {
  if (std::getenv("MTP_SLOW_TESTS") == nullptr) GTEST_SKIP() << "slow (a minute): ctest -L slow";
  const Output sim = runMtp("calibrate sysid --simulate");
  ASSERT_EQ(sim.status, 0) << sim.out;
  const Output o = calibrateThroughEmulator("sysid");
  ASSERT_EQ(o.status, 0) << o.out;
  expectThroughTheLink(o);
  // The poles are the motor's; the gain sees the link's one period of transport delay (§5).
  for (const char* k : {"a1", "a2"})
    EXPECT_NEAR(o.last.at(k).get<double>(), sim.last.at(k).get<double>(), 0.02 * std::abs(sim.last.at(k).get<double>()))
        << k << ": " << o.out;
  EXPECT_NEAR(o.last.at("b0").get<double>() / sim.last.at("b0").get<double>(), 1.0, 0.2) << o.out;
  // The fit on the held-out record is lower than on the simulation: the procedure records the
  // voltage it commanded, and a reply the pty delivers late (≈ 10 % at load 9) is applied one
  // period later (measured 75 %).
  EXPECT_GT(o.last.at("fit_percent").get<double>(), 60.0) << o.out;
}

TEST(CalibrateCommandStage, RefusesSimulatedPhysicsAndNamesAMissingDevice) {
  EXPECT_EQ(runMtp("calibrate friction --stage serial:/dev/pts/1 --truth-breakaway-v 1").status, 2);
  EXPECT_EQ(runMtp("calibrate friction --stage serial:relative").status, 2);
  const Output o = runMtp("calibrate magnification --stage serial:/nonexistent/ttyACM9");
  EXPECT_EQ(o.status, 1) << o.out;
  EXPECT_EQ(o.last.value("error", ""), "stage_open") << o.out;
  EXPECT_NE(o.last.value("message", "").find("/nonexistent/ttyACM9"), std::string::npos) << o.out;
}
