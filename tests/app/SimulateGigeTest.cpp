// `mtp simulate --camera-transport gige`: the closed loop with its camera served by a fake GigE
// Vision camera over real GVCP/GVSP on the loopback interface of a private network namespace
// (unshare -n, lo up: nothing reaches the machine's network), and the bad input of a hardware
// camera in a run: an unknown camera, the camera gone mid-run, a wrong pixel format, a GStreamer
// pipeline that fails to start. Each says which source and returns within its timeout. The
// namespace tests need root (CI is); elsewhere they are skipped, saying why.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>

#include "CliRun.h"
#include "mtp/io/RunFileReader.h"

namespace {

namespace fs = std::filesystem;
using cli_test::Output;

double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

TEST(SimulateGige, WithoutAravisTheGigeTransportIsRefusedByName) {
#ifdef MTP_HAVE_ARAVIS
  GTEST_SKIP() << "this build has Aravis (MTP_WITH_ARAVIS=ON)";
#else
  const Output o = cli_test::runMtp("simulate --path line --camera-transport gige");
  EXPECT_EQ(o.status, 2) << o.out;
  EXPECT_NE(o.out.find("MTP_WITH_ARAVIS"), std::string::npos) << o.out;
#endif
}

TEST(SimulateGige, UsageErrorsNameTheOption) {
  const Output fail = cli_test::runMtp("simulate --path line --camera-fail-at 1");
  EXPECT_EQ(fail.status, 2) << fail.out;
  EXPECT_NE(fail.out.find("--camera-transport gige"), std::string::npos) << fail.out;
  const Output bad = cli_test::runMtp("simulate --path line --camera-transport usb");
  EXPECT_EQ(bad.status, 2) << bad.out;
  EXPECT_NE(bad.out.find("--camera-transport"), std::string::npos) << bad.out;
#ifdef MTP_HAVE_ARAVIS
  const Output model = cli_test::runMtp("simulate --path line --camera-transport gige --vision model");
  EXPECT_EQ(model.status, 2) << model.out;
  EXPECT_NE(model.out.find("--vision render"), std::string::npos) << model.out;
#endif
}

#ifdef MTP_HAVE_ARAVIS

fs::path uniqueDir(const std::string& name) { return cli_test::freshTempDir("mtp-simgige", name); }

using cli_test::canUnshareNetwork;

// `mtp ARGS` in a private network namespace with only lo up; stderr merged into out.
Output runInNamespace(const std::string& args) {
  const std::string script = "ip link set lo up && " + std::string(MTP_CLI) + " " + args + " 2>&1";
  std::string quoted;
  for (char c : script) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return cli_test::runShell("unshare -n sh -c '" + quoted + "'");
}

TEST(SimulateGige, HysteresisAt60HzOverGigeStaysWithin5umAndWithin20PercentOfTheDirectCamera) {
  if (!canUnshareNetwork()) GTEST_SKIP() << "needs root for a private network namespace (unshare -n)";
  // Two real-time runs of the path (≈ 12 s): ctest -L slow (app_gige_closed_loop) sets the variable.
  if (std::getenv("MTP_GIGE_LOOP_TEST") == nullptr)
    GTEST_SKIP() << "the closed loop over GigE runs with ctest -L slow (MTP_GIGE_LOOP_TEST=1)";
  const std::string run = "simulate --path hysteresis --vision render --vision-hz 60 --realtime";
  const Output direct = runInNamespace(run);
  ASSERT_TRUE(direct.last.is_object()) << direct.out;
  const Output gige = runInNamespace(run + " --camera-transport gige");
  ASSERT_TRUE(gige.last.is_object()) << gige.out;
  const nlohmann::json& d = direct.last;
  const nlohmann::json& g = gige.last;
  EXPECT_EQ(d.value("camera_transport", ""), "direct");
  EXPECT_EQ(g.value("camera_transport", ""), "gige");
  EXPECT_EQ(gige.status, 0) << gige.out;
  EXPECT_TRUE(g.value("completed", false)) << g.dump();
  EXPECT_TRUE(g.at("faults").empty()) << g.dump();
  EXPECT_NE(g.value("camera", "").find("aravis:127.0.0.1"), std::string::npos) << g.dump();
  const double dMax = d.at("max_dev_um").get<double>(), gMax = g.at("max_dev_um").get<double>();
  EXPECT_LE(gMax, 5.0) << g.dump();
  // No worse than the direct camera by more than 20 % (a better GigE figure is the run-to-run
  // spread of two real-time runs, ±10 % on the project's machine).
  EXPECT_LE(gMax, 1.2 * dMax) << "direct " << dMax << " µm, GigE " << gMax << " µm";
  // The frames the estimator measured came over the transport.
  const nlohmann::json& st = g.at("camera_stream");
  EXPECT_EQ(st.value("transport", ""), "gige");
  EXPECT_GT(st.at("completed").get<std::uint64_t>(), 30u * g.at("completion_s").get<double>()) << st.dump();
  EXPECT_GE(st.at("served").get<std::uint64_t>(), st.at("completed").get<std::uint64_t>()) << st.dump();
  // Loopback loses little: at most one frame in twenty damaged or lost in transport (a frame
  // straddling the start, when nobody took the stream's buffers yet, arrives incomplete; the
  // frames the camera sent while the run was being set up found no free buffer: "unbuffered").
  EXPECT_LE(20 * (st.at("failed").get<std::uint64_t>() + st.at("lost").get<std::uint64_t>()),
            st.at("completed").get<std::uint64_t>())
      << st.dump();
  // The receiving threads ran at real-time priority (the namespace tests run as root).
  EXPECT_TRUE(st.value("stream_realtime", false)) << st.dump();
  EXPECT_TRUE(g.value("realtime_priority", false)) << g.dump();
  std::cout << "[ GigE loop ] hysteresis, 60 Hz render vision: max dev direct " << dMax << " µm, GigE " << gMax
            << " µm (rms " << d.at("rms_dev_um") << " / " << g.at("rms_dev_um") << "), f_vb " << d.at("f_vb_hz")
            << " / " << g.at("f_vb_hz") << " Hz; stream " << st.dump() << "\n";
}

TEST(SimulateGige, ACameraGoneMidRunFaultsVisionLossStopsTheStageAndTheRunFileSaysSo) {
  if (!canUnshareNetwork()) GTEST_SKIP() << "needs root for a private network namespace (unshare -n)";
  const auto work = uniqueDir("gone");
  const auto runFile = work / "gone.mtprun";
  const auto t0 = std::chrono::steady_clock::now();
  // A slow path: the camera's loss, not a fast stage's blind travel near a refused frame, ends it.
  const Output o = runInNamespace("simulate --path line --camera-transport gige --camera-fail-at 1 --out '" +
                                  runFile.string() + "'");
  const double took = secondsSince(t0);
  EXPECT_EQ(o.status, 1) << o.out;
  ASSERT_TRUE(o.last.is_object()) << o.out;
  EXPECT_FALSE(o.last.value("completed", true)) << o.last.dump();
  EXPECT_NE(o.last.at("faults").dump().find("vision_loss"), std::string::npos) << o.last.dump();
  EXPECT_EQ(o.last.value("state", ""), "faulted") << o.last.dump();
  // The camera's own last error names it: no frame within the receiver's timeout.
  ASSERT_TRUE(o.last.contains("camera_stream")) << o.last.dump();
  EXPECT_NE(o.last.at("camera_stream").value("last_error", "").find("aravis:127.0.0.1"), std::string::npos)
      << o.last.dump();
  // The run ended within the camera's timeout of the vision-loss limit, not the path's 10+ s.
  EXPECT_LT(took, 12.0) << o.out;
  EXPECT_LT(o.last.at("completion_s").get<double>(), 6.0) << o.last.dump();
  // The run file: failed for vision loss, the fault recorded as it fired, the drive zero after it
  // and the stage at rest at the end.
  auto reader = mtp::RunFileReader::open(runFile);
  ASSERT_TRUE(reader.ok()) << reader.error().message;
  EXPECT_EQ(reader->summary().status, mtp::RunStatus::Failed) << mtp::toJson(reader->summary()).dump();
  EXPECT_NE(reader->summary().reason.find("vision_loss"), std::string::npos) << reader->summary().reason;
  auto events = reader->events();
  ASSERT_TRUE(events.ok());
  double faultS = -1;
  bool cameraStopped = false;
  for (const auto& e : *events) {
    if (e.kind == "fault" && e.text.find("vision_loss") != std::string::npos) faultS = e.t_s;
    if (e.kind == "camera" && e.text.find("stopped serving") != std::string::npos) cameraStopped = true;
  }
  EXPECT_TRUE(cameraStopped);
  ASSERT_GE(faultS, 0) << "no vision_loss fault event";
  auto ticks = reader->ticks();
  ASSERT_TRUE(ticks.ok());
  ASSERT_FALSE(ticks->empty());
  int after = 0;
  for (const auto& t : *ticks) {
    if (t.t_s <= faultS) continue;
    ++after;
    EXPECT_EQ(t.x.voltage_v, 0.0) << "t = " << t.t_s << " s";
    EXPECT_EQ(t.y.voltage_v, 0.0) << "t = " << t.t_s << " s";
    if (t.x.voltage_v != 0.0 || t.y.voltage_v != 0.0) break;
  }
  const auto& last = ticks->back();
  EXPECT_LT(std::abs(last.x.encoder_um - (*ticks)[ticks->size() - 2].x.encoder_um), 1.0);
  fs::remove_all(work);
}

TEST(SimulateGige, AnUnknownGenicamCameraIsNamedWithinItsTimeout) {
  if (!canUnshareNetwork()) GTEST_SKIP() << "needs root for a private network namespace (unshare -n)";
  // No route to 10.0.0.99 in the namespace: the open fails, naming the source.
  const auto t0 = std::chrono::steady_clock::now();
  const Output o = runInNamespace("simulate --path line --camera 'aravis:10.0.0.99?timeout_s=1'");
  const double took = secondsSince(t0);
  EXPECT_NE(o.status, 0) << o.out;
  EXPECT_NE(o.out.find("aravis:10.0.0.99"), std::string::npos) << o.out;
  EXPECT_LT(took, 15.0) << o.out;
}

TEST(SimulateGige, AWrongPixelFormatIsRefusedNamingTheSourceAndTheFormat) {
  const Output o = cli_test::runMtp("simulate --path line --camera 'aravis:10.0.0.99?pixel_format=RGB8'");
  EXPECT_NE(o.status, 0) << o.out;
  EXPECT_NE(o.out.find("aravis:10.0.0.99"), std::string::npos) << o.out;
  EXPECT_NE(o.out.find("RGB8"), std::string::npos) << o.out;
}

#endif  // MTP_HAVE_ARAVIS

TEST(SimulateGige, AGstreamerPipelineThatFailsToStartIsNamedWithinTheTimeout) {
  const auto t0 = std::chrono::steady_clock::now();
  const Output o = cli_test::runMtp("simulate --path line --camera 'gst:nosuchelement ! appsink'");
  const double took = secondsSince(t0);
  EXPECT_NE(o.status, 0) << o.out;
  EXPECT_NE(o.out.find("gst:nosuchelement"), std::string::npos) << o.out;
  EXPECT_LT(took, 15.0) << o.out;
}

}  // namespace
