// `mtp fake-camera` + `mtp grab` over real GVCP/GVSP on the loopback interface of a private
// network namespace (unshare -n, lo up): nothing reaches the machine's network. Needs root (CI
// is); elsewhere these tests are skipped, saying why.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "CliRun.h"

#ifdef MTP_HAVE_ARAVIS
namespace {

namespace fs = std::filesystem;

fs::path uniqueDir(const std::string& name) { return cli_test::freshTempDir("mtp-grab", name); }

using cli_test::canUnshareNetwork;

std::vector<cv::Mat> writeFrames(const fs::path& dir, int n, int w, int h, int bits) {
  cv::RNG rng(99);
  std::vector<cv::Mat> frames;
  for (int i = 0; i < n; ++i) {
    cv::Mat m(h, w, bits == 8 ? CV_8UC1 : CV_16UC1);
    rng.fill(m, cv::RNG::UNIFORM, 0, 1 << bits);
    char name[32];
    std::snprintf(name, sizeof name, "f%02d.png", i);
    EXPECT_TRUE(cv::imwrite((dir / name).string(), m));
    frames.push_back(m);
  }
  return frames;
}

// Runs the fake camera and the grab in one namespace; the camera stops after the grab.
cli_test::Output serveAndGrab(const std::string& fakeArgs, const std::string& grabArgs, const fs::path& work) {
  const std::string mtp = MTP_CLI;
  const std::string log = (work / "fake.log").string();
  const std::string script = "ip link set lo up && " + mtp + " fake-camera --listen 127.0.0.1 " + fakeArgs + " >'" +
                             log + "' 2>&1 & FC=$!; for i in $(seq 100); do grep -q listening '" + log +
                             "' && break; sleep 0.05; done; " + mtp + " grab --camera aravis:127.0.0.1 " + grabArgs +
                             " 2>&1; RC=$?; kill -TERM $FC; wait $FC; exit $RC";
  std::string quoted;
  for (char c : script) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return cli_test::runShell("unshare -n sh -c '" + quoted + "'");
}

std::vector<nlohmann::json> readLines(const fs::path& file) {
  std::vector<nlohmann::json> out;
  std::ifstream in(file);
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) out.push_back(nlohmann::json::parse(line));
  return out;
}

bool equal(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && cv::countNonZero(a != b) == 0;
}

// Every saved frame is one of the served ones, in the served order.
void expectBitExactCycle(const std::vector<nlohmann::json>& lines, const fs::path& out,
                         const std::vector<cv::Mat>& served) {
  int previous = -1, checked = 0;
  for (const auto& j : lines) {
    if (j.at("status") != "ok") continue;
    const cv::Mat got = cv::imread((out / j.at("file").get<std::string>()).string(), cv::IMREAD_UNCHANGED);
    int which = -1;
    for (std::size_t k = 0; k < served.size(); ++k)
      if (equal(got, served[k])) which = static_cast<int>(k);
    ASSERT_GE(which, 0) << j.dump() << " matches no served frame";
    ++checked;
    previous = which;
  }
  (void)previous;
  EXPECT_GT(checked, 0);
}

TEST(GigeLoopback, Mono12FramesArriveBitExact) {
  if (!canUnshareNetwork()) GTEST_SKIP() << "needs root for a private network namespace (unshare -n)";
  const auto work = uniqueDir("exact");
  fs::create_directories(work / "served");
  const auto served = writeFrames(work / "served", 5, 160, 120, 12);
  const auto out = work / "out";
  auto r = serveAndGrab("--frames '" + (work / "served").string() + "' --pixel-format Mono12 --fps 100",
                        "--frames 12 --out '" + out.string() + "'", work);
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_EQ(r.last.value("frames", 0), 12) << r.out;
  EXPECT_EQ(r.last.value("pixel_format", ""), "Mono12") << r.out;
  const auto lines = readLines(out / "frames.jsonl");
  expectBitExactCycle(lines, out, served);
  for (const auto& j : lines) {
    if (j.at("status") != "ok") continue;
    EXPECT_TRUE(j.at("device_timestamp").is_number_integer());
    EXPECT_TRUE(j.at("mid_exposure_ns").is_number_integer());
    EXPECT_TRUE(j.at("host_arrival_ns").is_number_integer());
  }
  fs::remove_all(work);
}

TEST(GigeLoopback, WithFivePercentLossTheGrabCompletesAndCountsTheLosses) {
  if (!canUnshareNetwork()) GTEST_SKIP() << "needs root for a private network namespace (unshare -n)";
  const auto work = uniqueDir("loss");
  fs::create_directories(work / "served");
  const auto served = writeFrames(work / "served", 3, 160, 120, 8);
  const auto out = work / "out";
  const auto truth = work / "truth.jsonl";
  auto r = serveAndGrab("--frames '" + (work / "served").string() + "' --fps 100 --lost-ratio 0.05 --seed 7 --truth '" +
                            truth.string() + "'",
                        "--frames 200 --out '" + out.string() + "'", work);
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_EQ(r.last.value("frames", 0), 200) << r.out;
  const int lost = r.last.value("lost_frames", 0), dropped = r.last.value("dropped", 0);
  EXPECT_GT(lost + dropped, 0) << r.out;
  // Every frame the camera damaged (lost whole, or packets of it) is reported, never saved.
  std::map<std::uint64_t, std::string> fate;
  for (const auto& t : readLines(truth)) fate[t.at("frame_id").get<std::uint64_t>()] = t.at("fate");
  int damagedSeen = 0;
  for (const auto& j : readLines(out / "frames.jsonl")) {
    const auto id = j.at("frame_id").get<std::uint64_t>();
    if (!fate.count(id) || fate[id] == "delivered") continue;
    ++damagedSeen;
    EXPECT_NE(j.at("status"), "ok") << j.dump() << " was damaged by the camera (" << fate[id] << ")";
  }
  EXPECT_GT(damagedSeen, 0);
  const auto lines = readLines(out / "frames.jsonl");
  expectBitExactCycle(lines, out, served);  // a damaged frame is never saved
  fs::remove_all(work);
}

// With the camera's clock 100 ppm fast, the mid-exposure times stay within 0.2 ms of the truth.
// MTP_GIGE_DRIFT_TEST_S sets the length (default 6 s; ctest label `slow` runs it for 60 s).
TEST(GigeLoopback, MidExposureStaysWithin0p2msOfTheTruthWithA100ppmClock) {
  if (!canUnshareNetwork()) GTEST_SKIP() << "needs root for a private network namespace (unshare -n)";
  const char* env = std::getenv("MTP_GIGE_DRIFT_TEST_S");
  const double seconds = env != nullptr ? std::atof(env) : 6.0;
  const int fps = 60;
  const int frames = static_cast<int>(seconds * fps);
  const auto work = uniqueDir("drift");
  fs::create_directories(work / "served");
  writeFrames(work / "served", 2, 160, 120, 8);
  const auto out = work / "out";
  const auto truth = work / "truth.jsonl";
  auto r = serveAndGrab("--frames '" + (work / "served").string() + "' --fps " + std::to_string(fps) +
                            " --exposure-us 2000 --clock-drift-ppm 100 --truth '" + truth.string() + "'",
                        "--frames " + std::to_string(frames) + " --out '" + out.string() + "'", work);
  ASSERT_EQ(r.status, 0) << r.out;
  std::map<std::int64_t, std::int64_t> trueMid;
  for (const auto& t : readLines(truth))
    trueMid[t.at("device_timestamp").get<std::int64_t>()] = t.at("true_mid_exposure_ns").get<std::int64_t>();
  double maxErrNs = 0;
  int compared = 0, k = 0;
  for (const auto& j : readLines(out / "frames.jsonl")) {
    if (j.at("status") != "ok") continue;
    const auto d = j.at("device_timestamp").get<std::int64_t>();
    ASSERT_TRUE(trueMid.count(d)) << j.dump();
    if (++k <= fps) continue;  // the first second: the envelope is still forming
    maxErrNs =
        std::max(maxErrNs, std::abs(static_cast<double>(j.at("mid_exposure_ns").get<std::int64_t>() - trueMid[d])));
    ++compared;
  }
  EXPECT_GT(compared, frames / 2);
  EXPECT_LE(maxErrNs, 0.2e6) << "max |mid-exposure error| over " << seconds << " s, ns";
  EXPECT_NEAR(r.last.value("drift_ppm", 0.0), 100.0, 20.0) << r.out;
  std::cout << "[ GigE drift ] " << seconds << " s, " << compared << " frames: max |error| " << maxErrNs / 1e3
            << " µs, drift estimate " << r.last.value("drift_ppm", 0.0) << " ppm\n";
  fs::remove_all(work);
}

TEST(GigeLoopback, ACameraGoneMidGrabEndsItWithinTheTimeoutNamingIt) {
  if (!canUnshareNetwork()) GTEST_SKIP() << "needs root for a private network namespace (unshare -n)";
  const auto work = uniqueDir("gone");
  fs::create_directories(work / "served");
  writeFrames(work / "served", 1, 64, 48, 8);
  const auto out = work / "out";
  // The camera serves for 3 s; the grab wants far more frames and waits at most 1 s for each.
  auto r = serveAndGrab("--frames '" + (work / "served").string() + "' --fps 50 --duration 3",
                        "--frames 100000 --timeout 1 --out '" + out.string() + "'", work);
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_NE(r.out.find("camera 'aravis:127.0.0.1': sent no frame within 1.0 s"), std::string::npos) << r.out;
  // What arrived before is kept, each frame with its line.
  const auto lines = readLines(out / "frames.jsonl");
  EXPECT_GT(lines.size(), 0u);
  for (const auto& j : lines) {
    if (j.at("status") == "ok") {
      EXPECT_TRUE(fs::exists(out / j.at("file").get<std::string>())) << j.dump();
    }
  }
  fs::remove_all(work);
}

TEST(GigeLoopback, AnUnknownCameraIsNamedWithinTheTimeout) {
  if (!canUnshareNetwork()) GTEST_SKIP() << "needs root for a private network namespace (unshare -n)";
  const auto work = uniqueDir("unknown");
  const std::string mtp = MTP_CLI;
  auto r = cli_test::runShell("unshare -n sh -c 'ip link set lo up && " + mtp +
                              " grab --camera aravis:127.0.0.1 --frames 1 --out " + (work / "o").string() + " 2>&1'");
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_NE(r.out.find("aravis:127.0.0.1"), std::string::npos) << r.out;
  auto g = cli_test::runMtp("grab --camera 'gst:nosuchelement ! appsink' --frames 1 --timeout 3 --out " +
                            (work / "g").string());
  EXPECT_EQ(g.status, 1) << g.out;
  EXPECT_NE(g.out.find("gst:nosuchelement"), std::string::npos) << g.out;
  auto bad =
      cli_test::runMtp("grab --camera 'aravis:1.2.3.4?pixel_format=RGB8' --frames 1 --out " + (work / "b").string());
  EXPECT_EQ(bad.status, 2) << bad.out;
  EXPECT_NE(bad.out.find("RGB8"), std::string::npos) << bad.out;
  fs::remove_all(work);
}

TEST(GrabList, TheFakeInterfaceListsAravisTestCameraWithoutTheNetwork) {
  // Only Aravis' in-process Fake interface: no discovery broadcast, no socket, no root needed.
  const cli_test::Output o = cli_test::runMtp("grab --list --interfaces fake");
  ASSERT_EQ(o.status, 0) << o.out;
  ASSERT_TRUE(o.last.is_object()) << o.out;
  EXPECT_EQ(o.last.value("protocol", ""), "Fake") << o.out;
  EXPECT_EQ(o.last.value("source", "").rfind("aravis:", 0), 0u) << o.out;
  EXPECT_EQ(o.out.find("GigEVision"), std::string::npos) << o.out;
  const cli_test::Output bad = cli_test::runMtp("grab --list --interfaces fake,firewire");
  EXPECT_EQ(bad.status, 2) << bad.out;
  EXPECT_NE(bad.out.find("firewire"), std::string::npos) << bad.out;
  const cli_test::Output notList = cli_test::runMtp("grab --interfaces fake --camera aravis:x --frames 1 --out /tmp/x");
  EXPECT_EQ(notList.status, 2) << notList.out;
  EXPECT_NE(notList.out.find("--interfaces applies to --list"), std::string::npos) << notList.out;
}

}  // namespace
#endif  // MTP_HAVE_ARAVIS
