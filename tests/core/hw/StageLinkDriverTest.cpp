// StageLinkDriver against the firmware's device code (StageLinkPeer.h) on a pseudo-terminal and on
// UDP loopback (in a private network namespace): handshake, version refusal, ticks and replies,
// CRC errors, SEQ gaps, the device's watchdog, e-stop, limit switches, an unplugged device, a
// device that stops ticking, a second host, bad specs.
#include <gtest/gtest.h>
#include <net/if.h>
#include <sched.h>
#include <sys/ioctl.h>

#include <functional>
#include <thread>

#include "PrivateNetwork.h"
#include "StageLinkPeer.h"
#include "mtp/hw/HwErrc.h"
#include "mtp/hw/StageLinkDriver.h"

namespace mtp {
namespace {

using test::StageLinkPeer;

StageLinkOptions tolerant() {
  StageLinkOptions o;
  o.linkLossPeriods = 200;  // a loaded test machine must not look like a lost link
  return o;
}

std::unique_ptr<StageLinkDriver> connect(const StageLinkPeer& peer, const StageLinkOptions& o = tolerant()) {
  auto d = StageLinkDriver::open(peer.spec(), o);
  EXPECT_TRUE(d.ok()) << (d.ok() ? "" : d.error().message);
  return d.ok() ? std::move(d).value() : nullptr;
}

struct LoopResult {
  int ticks = 0;
  std::int64_t missed = 0;
  bool timedOut = false;
  std::int64_t timedOutAfterNs = 0;  // from the last good tick
};

// Runs up to n ticks as RunSession's control thread does: wait for the period's frame, read, act.
LoopResult runTicks(StageLinkDriver& d, int n, const std::function<void(int, const StageReadout&)>& act) {
  LoopResult r;
  BenchClock& c = d.clock();
  const std::int64_t p = d.periodNs();
  std::int64_t t = c.nowNs();
  std::int64_t lastGood = test::peerNowNs();
  for (int i = 0; i < n; ++i) {
    ClockWait w = c.waitUntil(t, p);
    if (w.timedOut) {
      r.timedOut = true;
      r.timedOutAfterNs = test::peerNowNs() - lastGood;
      return r;
    }
    if (w.missed > 0) {
      r.missed += w.missed;
      t += w.missed * p;
      (void)c.waitUntil(t, p);
    }
    lastGood = test::peerNowNs();
    act(i, d.read());
    ++r.ticks;
    t += p;
  }
  return r;
}

TEST(StageLinkDriver, HandshakeReportsTheDeviceAndTicksOnItsFrames) {
  auto peer = StageLinkPeer::pty();
  ASSERT_TRUE(peer);
  auto d = connect(*peer);
  ASSERT_TRUE(d);
  const StageLinkHandshake& h = d->handshake();
  EXPECT_EQ(h.protocolVersion, 1);
  EXPECT_EQ(h.deviceId, 0xC0FFEE01u);
  EXPECT_EQ(h.axes, 3);
  EXPECT_EQ(h.missedReplyLimit, 10);
  EXPECT_EQ(h.controlPeriodUs, 2000u);
  EXPECT_EQ(h.countsPerRev[0], 1000u);
  EXPECT_EQ(d->periodNs(), 2'000'000);
  EXPECT_NE(d->describe().find("0xC0FFEE01"), std::string::npos) << d->describe();
  EXPECT_NE(d->describe().find(peer->path()), std::string::npos) << d->describe();
  // +2 V on X: 20 counts per period on the peer's plant; the loop's time follows the device's.
  std::vector<std::int64_t> times;
  const LoopResult r = runTicks(*d, 200, [&](int, const StageReadout&) {
    times.push_back(d->clock().nowNs());
    ASSERT_TRUE(d->drive({2.0, -1.0, 0.0}).ok());
  });
  EXPECT_EQ(r.ticks, 200);
  EXPECT_FALSE(r.timedOut);
  for (std::size_t k = 1; k < times.size(); ++k) EXPECT_EQ((times[k] - times[k - 1]) % 2'000'000, 0) << k;
  const StageReadout last = d->read();
  const double umPerCount = kLcamUmPerRad * 6.283185307179586 / 1000;
  EXPECT_GT(last.encoder[0], 100 * 20 * umPerCount);  // most periods were driven at +2 V
  EXPECT_LT(last.encoder[1], -100 * 10 * umPerCount);
  const StageLinkCounters c = d->counters();
  EXPECT_GE(c.frames, 200u);
  EXPECT_GE(c.repliesSent, 200u);
  EXPECT_EQ(c.crcErrors, 0u);
  // The device applied the commands with the sequence they answered.
  int enabledWith2V = 0;
  for (const auto& t : peer->log())
    if (t.enabled && t.mv[0] == 2000 && t.mv[1] == -1000) ++enabledWith2V;
  EXPECT_GT(enabledWith2V, 150);
}

TEST(StageLinkDriver, AnotherProtocolVersionIsRefusedNamingDeviceAndVersions) {
  auto peer = StageLinkPeer::pty(2000, 2);
  ASSERT_TRUE(peer);
  auto d = StageLinkDriver::open(peer->spec(), tolerant());
  ASSERT_FALSE(d.ok());
  EXPECT_EQ(d.error().code, HwErrc::StageVersion);
  const std::string& m = d.error().message;
  EXPECT_NE(m.find("version 2"), std::string::npos) << m;
  EXPECT_NE(m.find("version 1"), std::string::npos) << m;
  EXPECT_NE(m.find(peer->path()), std::string::npos) << m;
  EXPECT_NE(m.find("0xC0FFEE01"), std::string::npos) << m;
}

TEST(StageLinkDriver, ASilentDeviceIsRefusedAfterTheHandshakeTimeout) {
  auto peer = StageLinkPeer::pty();
  ASSERT_TRUE(peer);
  peer->dropHostBytes = true;  // never hears the HELLO
  StageLinkOptions o = tolerant();
  o.handshakeTimeoutS = 0.3;
  auto d = StageLinkDriver::open(peer->spec(), o);
  ASSERT_FALSE(d.ok());
  EXPECT_EQ(d.error().code, HwErrc::StageNoAnswer);
  EXPECT_NE(d.error().message.find(peer->path()), std::string::npos) << d.error().message;
}

TEST(StageLinkDriver, ASecondHostIsRefused) {
  auto peer = StageLinkPeer::pty();
  ASSERT_TRUE(peer);
  auto first = connect(*peer);
  ASSERT_TRUE(first);
  auto second = StageLinkDriver::open(peer->spec(), tolerant());
  ASSERT_FALSE(second.ok());
  EXPECT_EQ(second.error().code, HwErrc::StageBusy);
  EXPECT_NE(second.error().message.find(peer->path()), std::string::npos) << second.error().message;
  EXPECT_NE(second.error().message.find("another host"), std::string::npos) << second.error().message;
  // The first host is unaffected; once it closes, the device can be opened again.
  EXPECT_FALSE(runTicks(*first, 20, [&](int, const StageReadout&) { (void)first->drive({0, 0, 0}); }).timedOut);
  first.reset();
  EXPECT_TRUE(StageLinkDriver::open(peer->spec(), tolerant()).ok());
}

TEST(StageLinkDriver, CorruptFramesAreCountedAsCrcErrorsAndSequenceGaps) {
  auto peer = StageLinkPeer::pty();
  ASSERT_TRUE(peer);
  auto d = connect(*peer);
  ASSERT_TRUE(d);
  LoopResult r = runTicks(*d, 20, [&](int, const StageReadout&) { (void)d->drive({0, 0, 0}); });
  peer->corruptFrames = 4;
  r = runTicks(*d, 100, [&](int, const StageReadout&) { (void)d->drive({0, 0, 0}); });
  EXPECT_FALSE(r.timedOut);
  const StageLinkCounters c = d->counters();
  EXPECT_EQ(c.crcErrors, 4u);
  EXPECT_EQ(c.seqGaps, 4u);  // a dropped frame is a frame lost
  // (A 0xA5 inside a rejected frame is rescanned as a candidate: framing errors may add to these.)
  EXPECT_GE(r.missed, 1);  // the loop skipped the periods whose frame never came
}

TEST(StageLinkDriver, SequenceGapsAreCountedAndSkippedByTheClock) {
  auto peer = StageLinkPeer::pty();
  ASSERT_TRUE(peer);
  auto d = connect(*peer);
  ASSERT_TRUE(d);
  (void)runTicks(*d, 20, [&](int, const StageReadout&) { (void)d->drive({0, 0, 0}); });
  const std::uint64_t before = d->counters().seqGaps;
  peer->skipFrames = 3;
  const LoopResult r = runTicks(*d, 50, [&](int, const StageReadout&) { (void)d->drive({0, 0, 0}); });
  EXPECT_EQ(d->counters().seqGaps - before, 3u);
  EXPECT_GE(r.missed, 3);
  EXPECT_FALSE(r.timedOut);
}

TEST(StageLinkDriver, LostRepliesTripTheDeviceWatchdogWithinNPlusOnePeriods) {
  auto peer = StageLinkPeer::pty(2000, 1, 3);
  ASSERT_TRUE(peer);
  auto d = connect(*peer);
  ASSERT_TRUE(d);
  (void)runTicks(*d, 50, [&](int, const StageReadout&) { (void)d->drive({1.0, 0, 0}); });
  peer->dropHostBytes = true;
  const std::size_t cut = peer->log().size();
  bool sawWatchdog = false;
  (void)runTicks(*d, 30, [&](int, const StageReadout& s) {
    sawWatchdog = sawWatchdog || s.has(StageFault::Watchdog);
    (void)d->drive({1.0, 0, 0});
  });
  EXPECT_TRUE(sawWatchdog);
  const auto log = peer->log();
  ASSERT_GT(log.size(), cut + 10);
  // The last tick before the cut may still apply a reply that was already received; from there
  // the output is zeroed at the N-th period without a reply (N = 3), and stays zero.
  std::size_t zeroAt = 0;
  for (std::size_t k = cut; k < log.size(); ++k)
    if (!log[k].enabled && (log[k].status & STAGELINK_ST_FAULT_WATCHDOG)) {
      zeroAt = k;
      break;
    }
  ASSERT_GT(zeroAt, 0u);
  EXPECT_LE(zeroAt - cut, 3u + 1u);
  for (std::size_t k = zeroAt; k < log.size(); ++k) ASSERT_EQ(log[k].enabled, 0) << k;
}

TEST(StageLinkDriver, AnEStopReachesTheDeviceOutputWithinTwoPeriods) {
  auto peer = StageLinkPeer::pty();
  ASSERT_TRUE(peer);
  auto d = connect(*peer);
  ASSERT_TRUE(d);
  (void)runTicks(*d, 100, [&](int i, const StageReadout&) {
    if (i < 50)
      (void)d->drive({3.0, 0, 0});
    else
      d->stop();
  });
  const auto log = peer->log();
  // The tick whose frame the e-stop answered: the first logged tick after which FAULT_ESTOP shows.
  std::size_t firstEstop = 0;
  for (std::size_t k = 0; k < log.size(); ++k)
    if (log[k].status & STAGELINK_ST_FAULT_ESTOP) {
      firstEstop = k;
      break;
    }
  ASSERT_GT(firstEstop, 0u);
  // Output: driving at 3 V until at most one tick after the e-stop was sent, then zero for good.
  std::size_t lastDriven = 0;
  for (std::size_t k = 0; k < log.size(); ++k)
    if (log[k].enabled) lastDriven = k;
  EXPECT_LE(firstEstop, lastDriven + 2);
  for (std::size_t k = firstEstop; k < log.size(); ++k) ASSERT_EQ(log[k].enabled, 0) << k;
  // The host's own e-stop is not an e-stop input fault; driving again clears it.
  EXPECT_FALSE(d->read().has(StageFault::EStopInput));
  int driven = 0;
  (void)runTicks(*d, 50, [&](int, const StageReadout& s) {
    EXPECT_FALSE(s.has(StageFault::EStopInput));
    (void)d->drive({1.0, 0, 0});
  });
  for (const auto& t : peer->log())
    if (t.enabled && t.mv[0] == 1000) ++driven;
  EXPECT_GT(driven, 30);
}

TEST(StageLinkDriver, AnEStopFromAnotherThreadZeroesAtOnceUntilTheLoopStops) {
  auto peer = StageLinkPeer::pty();
  ASSERT_TRUE(peer);
  auto d = connect(*peer);
  ASSERT_TRUE(d);
  std::size_t sentAt = 0;
  (void)runTicks(*d, 120, [&](int i, const StageReadout& s) {
    if (i == 40) {
      std::thread([&] { d->eStopNow(); }).join();  // the GUI's button
      sentAt = peer->log().size();
    }
    // The loop goes on commanding for a while (it has not seen the e-stop yet), then stops.
    if (i > 40) {
      EXPECT_FALSE(s.has(StageFault::EStopInput)) << i << ": this host's own e-stop";
    }
    if (i < 80)
      (void)d->drive({3.0, 0, 0});
    else
      d->stop();
  });
  ASSERT_GT(sentAt, 0u);
  const auto log = peer->log();
  // Zero from the first tick after the e-stop reached the device, through the loop's drive()s.
  std::size_t firstEstop = 0;
  for (std::size_t k = 0; k < log.size(); ++k)
    if (log[k].status & STAGELINK_ST_FAULT_ESTOP) {
      firstEstop = k;
      break;
    }
  ASSERT_GT(firstEstop, 0u);
  EXPECT_LE(firstEstop, sentAt + 2);
  for (std::size_t k = firstEstop; k < log.size(); ++k) ASSERT_EQ(log[k].enabled, 0) << k;
  EXPECT_EQ(peer->device().watchdog_trips, 0u) << "the held drive()s kept answering";
  // After the loop's stop(), driving again clears this host's e-stop and resumes.
  int driven = 0;
  (void)runTicks(*d, 50, [&](int, const StageReadout&) { (void)d->drive({1.0, 0, 0}); });
  for (const auto& t : peer->log())
    if (t.enabled && t.mv[0] == 1000) ++driven;
  EXPECT_GT(driven, 30);
}

TEST(StageLinkDriver, TheEStopInputAndLimitSwitchesAreReported) {
  auto peer = StageLinkPeer::pty();
  ASSERT_TRUE(peer);
  auto d = connect(*peer);
  ASSERT_TRUE(d);
  peer->inputs = STAGELINK_IN_LIMIT_X_POS;
  bool limit = false;
  (void)runTicks(*d, 50, [&](int, const StageReadout& s) {
    limit = limit || s.has(StageFault::LimitX);
    (void)d->drive({2.0, 0, 0});  // into the switch: blocked by the device
  });
  EXPECT_TRUE(limit);
  const auto log = peer->log();
  ASSERT_GT(log.size(), 20u);
  int blocked = 0;
  for (std::size_t k = log.size() - 20; k < log.size(); ++k)
    if (log[k].mv[0] == 0 && (log[k].status & STAGELINK_ST_DRIVE_LIMITED)) ++blocked;
  EXPECT_GE(blocked, 15);
  peer->inputs = STAGELINK_IN_ESTOP;
  bool estop = false;
  (void)runTicks(*d, 20, [&](int, const StageReadout& s) {
    estop = estop || s.has(StageFault::EStopInput);
    d->stop();
  });
  EXPECT_TRUE(estop);
}

TEST(StageLinkDriver, AnUnpluggedDeviceEndsTheWaitAtOnceWithALinkFault) {
  auto peer = StageLinkPeer::pty();
  ASSERT_TRUE(peer);
  auto d = connect(*peer);  // link loss after 200 periods: the hang-up must not wait for it
  ASSERT_TRUE(d);
  const LoopResult r = runTicks(*d, 5000, [&](int i, const StageReadout&) {
    if (i == 100) peer->unplug();
    (void)d->drive({0, 0, 0});
  });
  EXPECT_TRUE(r.timedOut);
  EXPECT_LT(r.ticks, 200);
  EXPECT_LT(r.timedOutAfterNs, 100'000'000);
  EXPECT_TRUE(d->read().has(StageFault::Link));
  EXPECT_TRUE(d->linkLost());
  EXPECT_NE(d->linkError().find("hung up"), std::string::npos) << d->linkError();
}

TEST(StageLinkDriver, ADeviceThatStopsTickingIsALinkLossAfterKPeriods) {
  auto peer = StageLinkPeer::pty();
  ASSERT_TRUE(peer);
  StageLinkOptions o;
  o.linkLossPeriods = 20;
  auto d = connect(*peer, o);
  ASSERT_TRUE(d);
  const LoopResult r = runTicks(*d, 5000, [&](int i, const StageReadout&) {
    if (i == 50) peer->paused = true;
    (void)d->drive({0, 0, 0});
  });
  EXPECT_TRUE(r.timedOut);
  EXPECT_GE(r.timedOutAfterNs, 19'000'000);
  EXPECT_TRUE(d->read().has(StageFault::Link));
  EXPECT_NE(d->linkError().find("no frame"), std::string::npos) << d->linkError();
}

TEST(StageLinkDriver, BadSpecsAndDevicesAreRefusedByName) {
  auto a = StageLinkDriver::open("tcp:host:1");
  ASSERT_FALSE(a.ok());
  EXPECT_EQ(a.error().code, HwErrc::StageSpec);
  auto b = StageLinkDriver::open("serial:dev/ttyACM0");
  ASSERT_FALSE(b.ok());
  EXPECT_EQ(b.error().code, HwErrc::StageSpec);
  auto c = StageLinkDriver::open("serial:/nonexistent/ttyACM9");
  ASSERT_FALSE(c.ok());
  EXPECT_EQ(c.error().code, HwErrc::StageOpen);
  EXPECT_NE(c.error().message.find("/nonexistent/ttyACM9"), std::string::npos) << c.error().message;
  auto n = StageLinkDriver::open("serial:/dev/null");
  ASSERT_FALSE(n.ok());
  EXPECT_EQ(n.error().code, HwErrc::StageNotSerial);
  auto u = StageLinkDriver::open("udp:127.0.0.1:99999");
  ASSERT_FALSE(u.ok());
  EXPECT_EQ(u.error().code, HwErrc::StageSpec);
}

TEST(StageLinkDriverUdp, HandshakeTicksAndCountersOverLoopback) {
  std::string why;
  if (!test::enterPrivateNetwork(why)) GTEST_SKIP() << why;
  auto peer = StageLinkPeer::udp();
  ASSERT_TRUE(peer);
  auto d = connect(*peer);
  ASSERT_TRUE(d);
  EXPECT_EQ(d->handshake().deviceId, 0xC0FFEE01u);
  EXPECT_NE(d->describe().find("udp:127.0.0.1:"), std::string::npos) << d->describe();
  peer->corruptFrames = 2;
  const LoopResult r = runTicks(*d, 200, [&](int, const StageReadout&) { (void)d->drive({1.0, 0, 0}); });
  EXPECT_FALSE(r.timedOut);
  EXPECT_EQ(d->counters().crcErrors, 2u);
  EXPECT_EQ(d->counters().seqGaps, 2u);
  EXPECT_GT(d->read().encoder[0], 0.0);
}

TEST(StageLinkDriverUdp, LostRepliesAreAWatchdogFaultOverUdpToo) {
  std::string why;
  if (!test::enterPrivateNetwork(why)) GTEST_SKIP() << why;
  auto peer = StageLinkPeer::udp(2000, 3);
  ASSERT_TRUE(peer);
  auto d = connect(*peer);
  ASSERT_TRUE(d);
  (void)runTicks(*d, 30, [&](int, const StageReadout&) { (void)d->drive({1.0, 0, 0}); });
  peer->dropHostBytes = true;
  bool watchdog = false;
  (void)runTicks(*d, 30, [&](int, const StageReadout& s) {
    watchdog = watchdog || s.has(StageFault::Watchdog);
    (void)d->drive({1.0, 0, 0});
  });
  EXPECT_TRUE(watchdog);
}

TEST(StageLinkDriverUdp, NoDeviceOnThePortIsRefused) {
  std::string why;
  if (!test::enterPrivateNetwork(why)) GTEST_SKIP() << why;
  StageLinkOptions o;
  o.handshakeTimeoutS = 0.3;
  auto d = StageLinkDriver::open("udp:127.0.0.1:9", o);
  ASSERT_FALSE(d.ok());
  EXPECT_TRUE(d.error().code == HwErrc::StageNoAnswer || d.error().code == HwErrc::StageLinkClosed) << d.error().name();
  EXPECT_NE(d.error().message.find("udp:127.0.0.1:9"), std::string::npos) << d.error().message;
}

}  // namespace
}  // namespace mtp
