// `mtp simulate`: last stdout line is the JSON summary; same seed → identical summary; usage and
// path errors exit 2 with a message; --out writes CSV or a run file; --camera replays a video.
#include <gtest/gtest.h>
#include "../core/runtime/StartSceneVideo.h"
#include "CliRun.h"

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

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
}

TEST(SimulateCommand, WritesCsvAndRunFile) {
  const auto dir = std::filesystem::temp_directory_path() / "mtp-simulate-test";
  std::filesystem::create_directories(dir);
  const auto csv = dir / "run.csv";
  const auto run = dir / "run.mtprun";
  std::filesystem::remove(csv);
  std::filesystem::remove(run);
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

}  // namespace
