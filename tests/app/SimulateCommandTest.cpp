// `mtp simulate`: last stdout line is the JSON summary; same seed → identical summary; usage and
// path errors exit 2 with a message; --out writes CSV or a run file; --camera replays a video.
#include <gtest/gtest.h>
#include <signal.h>
#include <sqlite3.h>
#include "../core/runtime/StartSceneVideo.h"
#include "CliRun.h"

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <string>
#include <thread>

#include "mtp/command/PathGenerators.h"
#include "mtp/io/RunFileReader.h"
#include "mtp/io/RunFileWriter.h"

namespace {

using cli_test::Output;

Output runMtp(const std::string& args) { return cli_test::runMtpSplit("simulate " + args); }

TEST(SimulateCommand, PrintsTheSummaryWithAllKeysAndIsReproducible) {
  const Output a = runMtp("--path line --vision model --seed 3");
  ASSERT_EQ(a.status, 0) << a.err;
  ASSERT_TRUE(a.last.is_object());
  for (const char* k : {"max_dev_um", "rms_dev_um", "completion_s", "f_tp_hz", "f_vb_hz", "predictor_error_rms_um",
                        "velocity_stops", "faults"})
    EXPECT_TRUE(a.last.contains(k)) << k;
  EXPECT_TRUE(a.last["faults"].empty());
  EXPECT_LE(a.last["max_dev_um"].get<double>(), 5.0);
  const Output b = runMtp("--path line --vision model --seed 3");
  EXPECT_EQ(a.last.dump(), b.last.dump());
}

TEST(SimulateCommand, EncoderFeedbackShowsTheGeometricErrors) {
  const Output v = runMtp("--path hysteresis --vision model --geometric-errors on");
  const Output e = runMtp("--path hysteresis --vision model --geometric-errors on --feedback encoder");
  ASSERT_EQ(v.status, 0) << v.err;
  ASSERT_EQ(e.status, 0) << e.err;
  EXPECT_GT(e.last["max_dev_um"].get<double>(), 2 * v.last["max_dev_um"].get<double>());
}

TEST(SimulateCommand, BadPathFileAndOptionsExitTwoWithAMessage) {
  const auto dir = std::filesystem::temp_directory_path() / "mtp-simulate-test";
  std::filesystem::create_directories(dir);
  const auto bad = dir / "bad.csv";
  std::ofstream(bad) << "t_s,x_um,y_um\n0,0,0\n0.1,oops,0\n";
  Output o = runMtp("--path " + bad.string());
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.err.find("line 3"), std::string::npos) << o.err;
  o = runMtp("--path /nonexistent/path.csv");
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.err.find("cannot read"), std::string::npos) << o.err;
  o = runMtp("--vision nonsense");
  EXPECT_EQ(o.status, 2);
  const auto slow = dir / "slow.nc";
  std::ofstream(slow) << "G1 X1 F0.00006\n";  // 24 bytes that asked for 1e8 samples (6.3 GB)
  o = runMtp("--path " + slow.string());
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.err.find("slow.nc: line 1: the path would last"), std::string::npos) << o.err;
  o = runMtp("--vision-hz 1e-9");
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.err.find("--vision-hz"), std::string::npos) << o.err;
  o = runMtp("--target-hz 1e9");
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.err.find("--target-hz"), std::string::npos) << o.err;
}

TEST(SimulateCommand, WritesCsvAndRunFile) {
  const auto dir = std::filesystem::temp_directory_path() / "mtp-simulate-test";
  std::filesystem::create_directories(dir);
  const auto csv = dir / "run.csv";
  const auto run = dir / "run.mtprun";
  std::filesystem::remove(csv);
  std::filesystem::remove(run);
  std::filesystem::remove(run.string() + "-wal");
  Output o = runMtp("--path line --vision model --out " + csv.string());
  ASSERT_EQ(o.status, 0) << o.err;
  std::ifstream f(csv);
  std::string header, row;
  std::getline(f, header);
  std::getline(f, row);
  EXPECT_EQ(header.rfind("t_s,desired_x_um", 0), 0u);
  EXPECT_FALSE(row.empty());
  o = runMtp("--path line --vision model --out " + run.string());
  ASSERT_EQ(o.status, 0) << o.err;
  EXPECT_GT(std::filesystem::file_size(run), 4096u);
}

TEST(SimulateCommand, CameraOptionReplaysARecordedVideoThroughTheEstimator) {
  // A recording of the start scene (target under the principal point, stage at rest) and a path
  // that holds the start: the run completes on the video's frames, measured by the real estimator.
  const mtp::Setup setup = mtp::defaultSetup();
  const auto video = mtp::testing_support::writeStartSceneVideo(setup, 60, "cli");
  ASSERT_FALSE(video.empty()) << "no MJPEG writer";
  const auto hold = std::filesystem::path(video).replace_extension(".csv");
  std::ofstream(hold) << "t_s,x_um,y_um\n0,0,0\n0.4,0,0\n";
  const Output o = runMtp("--camera " + video.string() + " --path " + hold.string());
  ASSERT_EQ(o.status, 0) << o.err << o.out;
  EXPECT_EQ(o.last["vision"], "render");
  EXPECT_NE(o.last["camera"].get<std::string>().find(video.string()), std::string::npos) << o.last.dump();
  EXPECT_TRUE(o.last["completed"].get<bool>()) << o.last.dump();
  EXPECT_TRUE(o.last["faults"].empty()) << o.last.dump();
  EXPECT_GE(o.last["frames"].get<int>(), 10) << o.last.dump();
  EXPECT_TRUE(o.last.contains("jitter_median_us")) << "real-time pacing";
  EXPECT_LT(o.last["max_dev_um"].get<double>(), 10.0) << "µm: held at the start (MJPEG costs a few): " << o.last.dump();

  // A missing camera or a vision mode that cannot use it: exit 2 with a message naming the problem.
  Output bad = runMtp("--camera /no/such/clip.avi --path " + hold.string());
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("/no/such/clip.avi"), std::string::npos) << bad.err;
  bad = runMtp("--camera " + video.string() + " --vision model");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("--vision render"), std::string::npos) << bad.err;
  std::filesystem::remove(video);
  std::filesystem::remove(hold);
}

TEST(SimulateCommand, CameraFramesOfAnotherSizeThanTheProfileAreRefusedByName) {
  // A camera delivering 320 x 240 px frames (a ROI or binning) to a 640 x 480 px profile: every
  // frame is refused (measuring it against the profile's principal point would be wrong), the run
  // ends with vision loss, and the summary says why.
  const auto dir = std::filesystem::temp_directory_path() / ("mtp-small-frames-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  for (int i = 0; i < 60; ++i) {
    cv::imwrite((dir / ("f" + std::to_string(i) + ".png")).string(), cv::Mat(240, 320, CV_8U, cv::Scalar(40)));
  }
  const auto hold = dir / "hold.csv";
  std::ofstream(hold) << "t_s,x_um,y_um\n0,0,0\n3,0,0\n";
  const Output o = runMtp("--camera " + dir.string() + " --path " + hold.string());
  EXPECT_NE(o.status, 0) << o.out;
  ASSERT_TRUE(o.last.is_object()) << o.out;
  EXPECT_FALSE(o.last["completed"].get<bool>()) << o.last.dump();
  EXPECT_NE(o.last["faults"].dump().find("vision_loss"), std::string::npos) << o.last.dump();
  const std::string why = o.last.value("vision_error", "");
  EXPECT_NE(why.find("320 x 240"), std::string::npos) << o.last.dump();
  EXPECT_NE(why.find("camera.width"), std::string::npos) << o.last.dump();
  std::filesystem::remove_all(dir);
}

}  // namespace

namespace {

std::filesystem::path freshDir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("mtp-simulate-" + name + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

/// A path that holds the start for `seconds` (a long run to interrupt).
std::filesystem::path holdPath(const std::filesystem::path& dir, double seconds) {
  const auto p = dir / "hold.csv";
  std::ofstream(p) << "t_s,x_um,y_um\n0,0,0\n" << seconds << ",0,0\n";
  return p;
}

/// Waits until a writer holds `run` (the simulation is under way).
bool waitLive(const std::filesystem::path& run) {
  for (int i = 0; i < 3000; ++i) {
    if (mtp::RunFileWriter::isLive(run)) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

}  // namespace

TEST(SimulateCommand, AnExistingOutIsRefusedUnlessOverwrite) {
  const auto dir = freshDir("exists");
  for (const char* name : {"old.mtprun", "old.csv"}) {
    const auto out = dir / name;
    std::ofstream(out) << "precious";
    Output o = runMtp("--path line --out " + out.string());
    EXPECT_EQ(o.status, 2) << name;
    EXPECT_NE(o.err.find(out.string()), std::string::npos) << o.err;
    EXPECT_NE(o.err.find("--overwrite"), std::string::npos) << o.err;
    EXPECT_EQ(slurp(out), "precious");
    o = runMtp("--path line --out " + out.string() + " --overwrite");
    EXPECT_EQ(o.status, 0) << o.err;
    EXPECT_NE(slurp(out), "precious");
  }
  // An empty directory is never replaced, with or without --overwrite.
  const auto folder = dir / "folder.mtprun";
  std::filesystem::create_directories(folder);
  Output o = runMtp("--path line --overwrite --out " + folder.string());
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.err.find("directory"), std::string::npos) << o.err;
  EXPECT_TRUE(std::filesystem::is_directory(folder));
}

TEST(SimulateCommand, NeverWritesOverAnInputOfTheCall) {
  const auto dir = freshDir("inputs");
  const auto profile = dir / "profile.json";
  std::ofstream(profile) << mtp::defaultSetup().document.dump(2);
  const std::string before = slurp(profile);
  Output o = runMtp("--path line --profile " + profile.string() + " --out " + profile.string() + " --overwrite");
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.err.find("--profile"), std::string::npos) << o.err;
  EXPECT_EQ(slurp(profile), before);
  const auto path = holdPath(dir, 0.2);
  const std::string pathBefore = slurp(path);
  o = runMtp("--path " + path.string() + " --out " + path.string() + " --overwrite");
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.err.find("--path"), std::string::npos) << o.err;
  EXPECT_EQ(slurp(path), pathBefore);
}

TEST(SimulateCommand, UpperCaseRunFileAndDanglingLinks) {
  const auto dir = freshDir("names");
  const auto upper = dir / "RUN.MTPRUN";
  Output o = runMtp("--path line --out " + upper.string());
  ASSERT_EQ(o.status, 0) << o.err;
  auto r = mtp::RunFileReader::open(upper);
  ASSERT_TRUE(r.ok()) << "upper-case .MTPRUN is a run file, not CSV: " << r.error().message;
  EXPECT_EQ(r->summary().status, mtp::RunStatus::Success);

  const auto link = dir / "link.csv";
  const auto target = dir / "target-elsewhere.csv";
  std::filesystem::create_symlink(target, link);
  o = runMtp("--path line --out " + link.string());
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.err.find("link.csv"), std::string::npos) << o.err;
  EXPECT_FALSE(std::filesystem::exists(target)) << "a dangling link is not followed";
}

TEST(SimulateCommand, OptionErrorsAreShortAndSayWhy) {
  Output o = runMtp("--vision-hz 0");
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.err.find("--vision-hz"), std::string::npos) << o.err;
  EXPECT_NE(o.err.find("> 0"), std::string::npos) << o.err;
  EXPECT_LT(o.err.size(), 300u) << "no 300-digit range: " << o.err;
  o = runMtp("--path circel");
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.err.find("circel"), std::string::npos) << o.err;
  EXPECT_NE(o.err.find("not a built-in"), std::string::npos) << o.err;
  for (const char* builtin : {"hysteresis", "line", "circle", "raster"})
    EXPECT_NE(o.err.find(builtin), std::string::npos) << o.err;
}

TEST(SimulateCommand, BuiltinPathsAreCoresOneDefinitionAndTheRunFileKeepsThePredictorError) {
  const auto dir = freshDir("builtins");
  for (const std::string& name : mtp::builtinPathNames()) {
    if (name == "hysteresis") continue;  // the longest; its definition never differed
    auto plan = mtp::builtinPath(name);
    ASSERT_TRUE(plan.ok()) << name;
    const auto file = dir / (name + ".mtprun");
    const Output o = runMtp("--path " + name + " --vision model --out " + file.string());
    ASSERT_EQ(o.status, 0) << name << ": " << o.err;
    auto run = mtp::RunFileReader::open(file);
    ASSERT_TRUE(run.ok()) << run.error().message;
    EXPECT_EQ(run->summary().path_name, plan->name);
    auto ticks = run->ticks();
    ASSERT_TRUE(ticks.ok());
    ASSERT_FALSE(ticks->empty());
    // Every commanded point lies on core's plan, and the run lasts at least the plan's time.
    double off = 0;
    for (const auto& t : *ticks) off = std::max(off, plan->distanceUm(t.x.desired_um, t.y.desired_um));
    EXPECT_LT(off, 1e-6) << name << ": the CLI ran another geometry";
    EXPECT_GE(o.last["completion_s"].get<double>(), plan->durationS() - 0.01) << name;
    EXPECT_LT(o.last["completion_s"].get<double>(), plan->durationS() + 3.0) << name << ": another speed";
    // ē recorded per tick: its RMS is the printed summary's.
    const double printed = o.last["predictor_error_rms_um"].get<double>();
    EXPECT_NEAR(mtp::predictorErrorRmsUm(*ticks), printed, 1e-6 * printed + 1e-12) << name;
  }
}

TEST(SimulateCommand, SigtermStopsTheRunClosesItAsStoppedAndPrintsTheSummary) {
  const auto dir = freshDir("sigterm");
  const auto run = dir / "term.mtprun";
  cli_test::Background bg =
      cli_test::startMtp("simulate --path " + holdPath(dir, 600).string() + " --out " + run.string());
  ASSERT_GT(bg.pid, 0);
  ASSERT_TRUE(waitLive(run));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  ASSERT_EQ(kill(bg.pid, SIGTERM), 0);
  const Output o = bg.wait();
  EXPECT_EQ(o.status, 128 + SIGTERM) << o.err;
  ASSERT_TRUE(o.last.is_object()) << o.out << o.err;
  EXPECT_EQ(o.last["stopped_by"], "SIGTERM");
  EXPECT_FALSE(o.last["completed"].get<bool>());
  const Output info = cli_test::runMtp("run-info " + run.string(), "2>/dev/null");
  ASSERT_EQ(info.status, 0) << info.out;
  EXPECT_EQ(info.last["status"], "stopped") << info.out;
  EXPECT_EQ(info.last["reason"], "stopped by SIGTERM");
  EXPECT_EQ(info.last["samples"], o.last["ticks"]) << "every tick up to the stop is in the file";
}

TEST(SimulateCommand, SigintStopsARealTimeRunAndASecondSignalAborts) {
  const auto dir = freshDir("sigint");
  const auto run = dir / "int.mtprun";
  const std::string hold = holdPath(dir, 60).string();
  cli_test::Background bg = cli_test::startMtp("simulate --realtime --path " + hold + " --out " + run.string());
  ASSERT_GT(bg.pid, 0);
  ASSERT_TRUE(waitLive(run));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ASSERT_EQ(kill(bg.pid, SIGINT), 0);
  Output o = bg.wait();
  EXPECT_EQ(o.status, 128 + SIGINT) << o.err;
  EXPECT_EQ(o.last["stopped_by"], "SIGINT") << o.out;
  EXPECT_EQ(o.last["ticks_dropped"], 0);
  Output info = cli_test::runMtp("run-info " + run.string(), "2>/dev/null");
  EXPECT_EQ(info.last["status"], "stopped") << info.out;

  // Two signals at once: the second does not wait for the orderly stop.
  const auto run2 = dir / "abort.mtprun";
  bg = cli_test::startMtp("simulate --realtime --path " + hold + " --out " + run2.string());
  ASSERT_TRUE(waitLive(run2));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  kill(bg.pid, SIGTERM);
  std::this_thread::sleep_for(std::chrono::milliseconds(2));
  kill(bg.pid, SIGTERM);
  bool signaled = false;
  o = bg.wait(&signaled);
  EXPECT_TRUE(signaled) << o.status << ' ' << o.err;
  info = cli_test::runMtp("run-info " + run2.string(), "2>/dev/null");
  ASSERT_EQ(info.status, 0) << info.out;
  EXPECT_EQ(info.last["status"], "interrupted") << info.out;
}

TEST(SimulateCommand, AReaderHoldingTheRunFileAtTheEndDoesNotFailIt) {
  const auto dir = freshDir("reader");
  const auto run = dir / "read.mtprun";
  cli_test::Background bg =
      cli_test::startMtp("simulate --realtime --path " + holdPath(dir, 1.0).string() + " --out " + run.string());
  ASSERT_TRUE(waitLive(run));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open_v2(run.c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, "BEGIN; SELECT count(*) FROM ticks;", nullptr, nullptr, nullptr), SQLITE_OK);
  const Output o = bg.wait();  // the reader keeps its transaction open until the run has ended
  sqlite3_exec(db, "COMMIT", nullptr, nullptr, nullptr);
  sqlite3_close(db);
  EXPECT_EQ(o.status, 0) << o.err;
  ASSERT_TRUE(o.last.is_object()) << "the summary is always printed: " << o.out << o.err;
  const Output info = cli_test::runMtp("run-info " + run.string(), "2>/dev/null");
  EXPECT_EQ(info.last["status"], "success") << info.out;
  EXPECT_EQ(info.last["samples"], o.last["ticks"]);
}

TEST(SimulateCommand, AFullDiskEndsTheRunWithAnErrorAndLeavesNoTruncatedCsv) {
  // A file-size limit (ulimit -f, 512-byte blocks in sh) fails write() as a full disk does.
  const auto dir = freshDir("full");
  const auto csv = dir / "big.csv";
  const Output o = cli_test::runShell("ulimit -f 64; " + std::string(MTP_CLI) + " simulate --path " +
                                      holdPath(dir, 30).string() + " --out " + csv.string() + " 2>&1");
  EXPECT_EQ(o.status, 1) << o.out;
  EXPECT_NE(o.out.find(csv.string()), std::string::npos) << o.out;
  EXPECT_NE(o.out.find("File too large"), std::string::npos) << o.out;
  EXPECT_FALSE(std::filesystem::exists(csv)) << "no truncated CSV";
  for (const auto& e : std::filesystem::directory_iterator(dir))
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
}
