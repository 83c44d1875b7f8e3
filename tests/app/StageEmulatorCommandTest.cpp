// `mtp stage-emulator` driven by the real StageLinkDriver and by `mtp simulate --stage`: the pty
// and UDP contracts (first line, SIGTERM), closed-loop runs through the link, the watchdog, limit
// switches, corrupt frames, an unplugged device (run file intact), a second host, a version
// mismatch, a hardware camera (a recording) with the device. UDP runs in a private network namespace
// (root), else it is skipped.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <net/if.h>
#include <sched.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/ioctl.h>
#include <sys/socket.h>

#include <chrono>
#include <thread>

#include "../core/hw/PrivateNetwork.h"
#include "../core/runtime/StartSceneVideo.h"
#include "CliRun.h"
#include "StageEmulatorProcess.h"
#include "mtp/hw/StageLinkDriver.h"
#include "mtp/io/RunFileReader.h"

namespace {

using cli_test::Output;

using Emulator = cli_test::StageEmulatorProcess;

std::filesystem::path freshDir(const std::string& name) {
  const auto d =
      std::filesystem::temp_directory_path() / ("mtp-stage-emulator-" + std::to_string(::getpid()) + "-" + name);
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

// A 0.8 s, 200 µm line then hold (short enough for a real-time test).
std::filesystem::path shortPath(const std::filesystem::path& dir) {
  const auto p = dir / "short.csv";
  std::ofstream(p) << "t_s,x_um,y_um\n0,0,0\n0.8,200,0\n1.2,200,0\n";
  return p;
}

Output simulate(const std::string& stage, const std::string& extra) {
  return cli_test::runMtpSplit("simulate --stage " + stage + " --vision render --vision-hz 60 " + extra);
}

TEST(StageEmulatorCommand, PtyPrintsItsDeviceFirstAndServesUntilSigterm) {
  Emulator e("--pty");
  ASSERT_TRUE(e.first.is_object()) << "no first line";
  const std::string dev = e.first.value("device", "");
  EXPECT_EQ(dev.rfind("/dev/pts/", 0), 0u) << dev;
  EXPECT_EQ(e.stage(), "serial:" + dev);
  {
    auto d = mtp::StageLinkDriver::open(e.stage());
    ASSERT_TRUE(d.ok()) << d.error().message;
    EXPECT_EQ((*d)->handshake().controlPeriodUs, 1000u);
    EXPECT_EQ((*d)->handshake().countsPerRev[0], 1000u);
    EXPECT_EQ((*d)->handshake().voltageMaxMv, 12240);
  }
  const Output o = e.terminate();
  EXPECT_EQ(o.status, 0) << o.err;
  EXPECT_EQ(o.last.value("stopped_by", ""), "SIGTERM") << o.out;
  EXPECT_GT(o.last.value("frames_ok", 0), 0) << o.out;  // the HELLO, replies and the STOP
}

TEST(StageEmulatorCommand, ARunThroughThePtyCompletesAndReportsTheLink) {
  const auto dir = freshDir("run");
  Emulator e("--pty --watchdog-periods 50");
  ASSERT_FALSE(e.stage().empty());
  const auto run = dir / "run.mtprun";
  const Output o = simulate(e.stage(), "--path " + shortPath(dir).string() + " --out " + run.string());
  ASSERT_EQ(o.status, 0) << o.err << o.out;
  EXPECT_TRUE(o.last.value("completed", false)) << o.out;
  ASSERT_TRUE(o.last.contains("link")) << o.out;
  const auto& link = o.last["link"];
  for (const char* k : {"frames", "late_replies", "crc_errors", "missed_max"}) EXPECT_TRUE(link.contains(k)) << k;
  EXPECT_GT(link.value("frames", 0), 1000);
  EXPECT_EQ(link.value("crc_errors", -1), 0);
  EXPECT_LT(o.last.value("max_dev_um", 1e9), 10.0) << o.out;
  EXPECT_GT(o.last.value("frames", 0), 30) << "the vision saw the stage";
  // The host's share of the round trip, and the round trip as the device timed it.
  EXPECT_GT(link.value("reply_max_us", -1), -1) << o.out;
  EXPECT_LE(link.value("replies_over_period", 1u << 30), link.value("replies_sent", 0u)) << o.out;
  auto r = mtp::RunFileReader::open(run);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->summary().status, mtp::RunStatus::Success);
  const Output dev = e.terminate();
  EXPECT_GT(dev.last.value("round_trips", 0), 1000) << dev.out;
  EXPECT_GT(dev.last.value("round_trip_max_us", 0), 0) << dev.out;
  EXPECT_LE(dev.last.value("round_trips_over_2_periods", 1u << 30), dev.last.value("round_trips_over_1_period", 0u))
      << dev.out;
  EXPECT_TRUE(dev.last.contains("tick_late_max_us")) << dev.out;
}

TEST(StageEmulatorCommand, LostRepliesEndTheRunWithStageLinkAndAnIntactRunFile) {
  const auto dir = freshDir("watchdog");
  Emulator e("--pty --drop-replies-after 0.5 --watchdog-periods 20");
  ASSERT_FALSE(e.stage().empty());
  const auto run = dir / "run.mtprun";
  const Output o = simulate(e.stage(), "--path " + shortPath(dir).string() + " --out " + run.string());
  EXPECT_EQ(o.status, 1) << o.err << o.out;
  ASSERT_TRUE(o.last.contains("faults")) << o.out;
  ASSERT_FALSE(o.last["faults"].empty()) << o.out;
  EXPECT_EQ(o.last["faults"][0], "stage_link") << o.out;
  auto r = mtp::RunFileReader::open(run);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->summary().status, mtp::RunStatus::Failed);
  EXPECT_GT(r->summary().samples, 400);
  // The device tripped its watchdog; the host saw it (both on the monotonic clock) at once.
  const Output dev = e.terminate();
  EXPECT_GT(dev.last.value("watchdog_trips", 0), 0) << dev.out;
  const std::int64_t dropped = dev.last.value("drop_started_ns", std::int64_t{0});
  const std::int64_t seen = o.last["link"].value("watchdog_seen_ns", std::int64_t{0});
  EXPECT_GT(dropped, 0) << dev.out;
  EXPECT_GT(seen, dropped) << o.out;
}

TEST(StageEmulatorCommand, AnUnpluggedDeviceIsACleanStageLinkFault) {
  const auto dir = freshDir("unplug");
  Emulator e("--pty --watchdog-periods 50");
  ASSERT_FALSE(e.stage().empty());
  const auto run = dir / "run.mtprun";
  cli_test::Background sim = cli_test::startMtp("simulate --stage " + e.stage() + " --vision render --path " +
                                                shortPath(dir).string() + " --out " + run.string());
  // Unplug once the run holds the device (its claim: flock) and has run for a while.
  bool claimed = false;
  for (int i = 0; i < 1000 && !claimed; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    const int fd = ::open(e.first.value("device", "").c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK);
    claimed = fd >= 0 && flock(fd, LOCK_EX | LOCK_NB) != 0;
    if (fd >= 0) ::close(fd);
  }
  ASSERT_TRUE(claimed) << "simulate never opened the device";
  std::this_thread::sleep_for(std::chrono::milliseconds(400));
  (void)e.terminate(SIGKILL);  // the device is gone: its pty closes
  const Output o = sim.wait();
  EXPECT_EQ(o.status, 1) << o.err << o.out;
  ASSERT_TRUE(o.last.is_object()) << o.out << o.err;
  ASSERT_FALSE(o.last["faults"].empty()) << o.out;
  EXPECT_EQ(o.last["faults"][0], "stage_link") << o.out;
  // A killed process closes its pty only after its memory is torn down: the host sees the hang-up
  // or, first, the silence (StageLinkDriverTest checks the hang-up path on its own).
  const std::string why = o.last["link"].value("link_error", "");
  EXPECT_TRUE(why.find("hung up") != std::string::npos || why.find("no frame") != std::string::npos) << o.out;
  auto r = mtp::RunFileReader::open(run);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->summary().status, mtp::RunStatus::Failed);
  auto ticks = r->ticks();
  ASSERT_TRUE(ticks.ok());
  EXPECT_EQ(static_cast<std::int64_t>(ticks->size()), r->summary().samples);
}

// A hardware camera with the StageLink stage: a recording of the start scene (target under the
// principal point) watches the device's stage, which the loop holds at the start; the frames are
// stamped on the host clock, the device's samples mapped onto it.
TEST(StageEmulatorCommand, AHardwareCameraAndTheDeviceRunTogether) {
  const mtp::Setup setup = mtp::defaultSetup();
  const auto video = mtp::testing_support::writeStartSceneVideo(setup, 60, "stage");
  ASSERT_FALSE(video.empty()) << "no MJPEG writer";
  const auto hold = std::filesystem::path(video).replace_extension(".csv");
  std::ofstream(hold) << "t_s,x_um,y_um\n0,0,0\n0.4,0,0\n";
  Emulator e("--pty --watchdog-periods 50");
  ASSERT_FALSE(e.stage().empty());
  const Output o = cli_test::runMtpSplit("simulate --stage " + e.stage() + " --camera " + video.string() + " --path " +
                                         hold.string());
  ASSERT_EQ(o.status, 0) << o.err << o.out;
  EXPECT_TRUE(o.last.value("completed", false)) << o.out;
  EXPECT_TRUE(o.last["faults"].empty()) << o.out;
  EXPECT_NE(o.last.value("camera", "").find(video.string()), std::string::npos)
      << "the recording, not the synthetic camera: " << o.out;
  EXPECT_GE(o.last.value("frames", 0), 10) << o.out;
  EXPECT_LT(o.last.value("max_dev_um", 1e9), 10.0) << "held at the start: " << o.out;
  ASSERT_TRUE(o.last.contains("link")) << o.out;
  EXPECT_GT(o.last["link"].value("frames", 0), 300) << "the loop ran on the device's frames: " << o.out;
#ifdef MTP_HAVE_ARAVIS
  // The GigE fake camera renders the simulated stage, not the device's: refused, saying so.
  const Output g =
      cli_test::runMtpSplit("simulate --stage " + e.stage() + " --camera-transport gige --path " + hold.string());
  EXPECT_EQ(g.status, 2) << g.out;
  EXPECT_NE(g.err.find("not the device's"), std::string::npos) << g.err;
#endif
  // A camera that does not open: a usage error naming it.
  const Output bad =
      cli_test::runMtpSplit("simulate --stage " + e.stage() + " --camera /no/such/clip.avi --path " + hold.string());
  EXPECT_EQ(bad.status, 2) << bad.out;
  EXPECT_NE(bad.err.find("/no/such/clip.avi"), std::string::npos) << bad.err;
  std::filesystem::remove(video);
  std::filesystem::remove(hold);
}

TEST(StageEmulatorCommand, ASecondHostAndAnotherVersionAreRefusedByName) {
  Emulator e("--pty");
  ASSERT_FALSE(e.stage().empty());
  {
    auto first = mtp::StageLinkDriver::open(e.stage());
    ASSERT_TRUE(first.ok()) << first.error().message;
    const Output o = simulate(e.stage(), "--path line");
    EXPECT_EQ(o.status, 1) << o.out;
    EXPECT_NE(o.err.find("another host"), std::string::npos) << o.err;
    EXPECT_NE(o.err.find(e.first.value("device", "?")), std::string::npos) << o.err;
  }
  Emulator v2("--pty --protocol-version 2");
  ASSERT_FALSE(v2.stage().empty());
  const Output o = simulate(v2.stage(), "--path line");
  EXPECT_EQ(o.status, 1) << o.out;
  EXPECT_NE(o.err.find("protocol version 2"), std::string::npos) << o.err;
  EXPECT_NE(o.err.find("version 1"), std::string::npos) << o.err;
}

TEST(StageEmulatorCommand, UsageErrorsNameTheOption) {
  Output o = cli_test::runMtpSplit("stage-emulator");
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.err.find("--pty"), std::string::npos) << o.err;
  o = cli_test::runMtpSplit("simulate --stage tcp:x:1 --path line");
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.err.find("tcp:x:1"), std::string::npos) << o.err;
  o = cli_test::runMtpSplit("simulate --stage serial:/dev/pts/0 --vision model --path line");
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.err.find("--vision render"), std::string::npos) << o.err;
}

TEST(StageEmulatorCommand, ALimitSwitchStopsTheRunAsATravelFault) {
  const auto dir = freshDir("limit");
  Emulator e("--pty --limit-switch-at 100 --watchdog-periods 50");
  ASSERT_FALSE(e.stage().empty());
  const Output o = simulate(e.stage(), "--feedback encoder --path " + shortPath(dir).string());
  EXPECT_EQ(o.status, 1) << o.err << o.out;
  ASSERT_FALSE(o.last["faults"].empty()) << o.out;
  EXPECT_EQ(o.last["faults"][0], "travel_limit") << o.out;
}

TEST(StageEmulatorCommand, CorruptFramesAreCountedAndTheRunCompletes) {
  const auto dir = freshDir("corrupt");
  Emulator e("--pty --corrupt-ratio 0.01 --seed 3 --watchdog-periods 50");
  ASSERT_FALSE(e.stage().empty());
  const Output o = simulate(e.stage(), "--path " + shortPath(dir).string());
  ASSERT_EQ(o.status, 0) << o.err << o.out;
  EXPECT_TRUE(o.last.value("completed", false)) << o.out;
  const auto& link = o.last["link"];
  EXPECT_GT(link.value("crc_errors", 0) + link.value("framing_errors", 0), 0) << o.out;
  EXPECT_GT(link.value("seq_gaps", 0), 0) << o.out;
  EXPECT_GT(link.value("device_crc_errors", 0), 0) << o.out;
}

TEST(StageEmulatorCommand, UdpRunsThroughTheLoopbackOfAPrivateNamespace) {
  std::string why;
  if (!mtp::test::enterPrivateNetwork(why)) GTEST_SKIP() << why;
  const auto dir = freshDir("udp");
  Emulator e("--udp 127.0.0.1:0 --watchdog-periods 50");
  ASSERT_EQ(e.stage().rfind("udp:127.0.0.1:", 0), 0u) << e.first.dump();
  const Output o = simulate(e.stage(), "--path " + shortPath(dir).string());
  ASSERT_EQ(o.status, 0) << o.err << o.out;
  EXPECT_TRUE(o.last.value("completed", false)) << o.out;
  EXPECT_GT(o.last["link"].value("frames", 0), 1000) << o.out;
}

}  // namespace
