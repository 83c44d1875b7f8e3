// `mtp stage-emulator`: a StageLink device (docs/stagelink.md) for a host to drive without
// hardware: the firmware's device code in front of the bench's simulated XYθ plant (StageEmulator.h).
//   --pty           a pseudo-terminal; the first stdout line is {"device": "/dev/pts/N", "stage":
//                   "serial:/dev/pts/N"}
//   --udp ADDR:PORT a UDP port (PORT 0: any free one); first line {"device": "ADDR:PORT", "stage":
//                   "udp:ADDR:PORT"}
// It serves until SIGINT / SIGTERM, then prints the device's counters as a last JSON line (exit 0).
// Fault injection: --drop-replies-after S, --delay-replies-ms D, --corrupt-ratio R,
// --limit-switch-at UM. Physics: the plant of `mtp simulate` (no friction) unless --friction on
// (static friction --breakaway-v V on X and Y, as the calibrations' simulated bench).
// Exit status: 0 done, 1 the device could not be opened, 2 usage.
#include <sched.h>
#include <sys/mman.h>

#include <iostream>

#include "CliErrc.h"
#include "CliSupport.h"
#include "CommandRegistry.h"
#include "SignalStop.h"
#include "StageEmulator.h"

namespace mtp::cli {
namespace {

struct Options {
  bool pty = false;
  std::string udp;
  StageEmulatorOptions device;
  std::uint64_t seed = 1;
  std::string friction = "off";
  double breakawayV = 1.25;
};

Runner setup(CLI::App& sub) {
  auto o = std::make_shared<Options>();
  CLI::Option* pty = sub.add_flag("--pty", o->pty, "serve on a pseudo-terminal (prints its path first)");
  CLI::Option* udp = sub.add_option("--udp", o->udp, "serve on this UDP ADDR:PORT (PORT 0: any free port)");
  pty->excludes(udp);
  sub.add_option("--drop-replies-after", o->device.dropRepliesAfterS,
                 "from S seconds after the host's HELLO, lose every byte from the host (the watchdog must act)")
      ->check(nonNegativeNumber("s"));
  sub.add_option("--delay-replies-ms", o->device.delayRepliesMs, "deliver the host's bytes D ms late")
      ->check(nonNegativeNumber("ms"))
      ->check(CLI::Range(0.0, 10000.0));
  sub.add_option("--corrupt-ratio", o->device.corruptRatio,
                 "flip one bit in this fraction of the frames, both directions")
      ->check(CLI::Range(0.0, 1.0));
  sub.add_option("--limit-switch-at", o->device.limitSwitchAtUm, "X and Y limit switches at ±UM from home")
      ->check(positiveNumber("µm"));
  sub.add_option("--control-hz", o->device.controlHz, "the device's control rate, Hz")
      ->check(CLI::Range(10.0, 10000.0));
  sub.add_option("--watchdog-periods", o->device.missedReplyLimit, "N: drive zeroed on the N-th missed reply")
      ->check(CLI::Range(1, 255));
  sub.add_option("--seed", o->seed, "seed of the fault injection")->check(seedValidator());
  sub.add_option("--friction", o->friction, "static friction on X and Y: on|off (default off, as `mtp simulate`)")
      ->check(CLI::IsMember({"on", "off"}));
  sub.add_option("--breakaway-v", o->breakawayV, "with --friction on: the breakaway voltage of X and Y, V")
      ->check(CLI::Range(0.01, 12.0));
  // For tests of the host's refusal: the protocol version the INFO frame reports.
  sub.add_option("--protocol-version", o->device.protocolVersion)->check(CLI::Range(0, 65535))->group("");
  return [o] {
    if (!o->pty && o->udp.empty()) throw UsageError("give --pty or --udp ADDR:PORT");
    SignalStop signals;
    o->device.seed = o->seed;
    SimulationTruth truth = SimulationTruth::forRuns(o->seed, 1.0 / o->device.controlHz);
    truth.friction = o->friction == "on";
    truth.breakawayV = o->breakawayV;
    Result<std::unique_ptr<StageEmulator>> e = Error{CliErrc::EmulatorOpen, "no transport chosen"};
    if (o->pty) {
      e = StageEmulator::openPty(truth, o->device);
    } else {
      const auto colon = o->udp.rfind(':');
      if (colon == std::string::npos || colon == 0 || colon + 1 == o->udp.size())
        throw UsageError("--udp '" + o->udp + "': expected ADDR:PORT");
      e = StageEmulator::openUdp(o->udp.substr(0, colon), o->udp.substr(colon + 1), truth, o->device);
    }
    if (!e.ok()) {
      std::cerr << "mtp stage-emulator: error: " << e.error().message << '\n';
      return 1;
    }
    StageEmulator& em = **e;
    // A board's timer does not stall: get as close as the process may (SCHED_FIFO above the
    // host's reader (79) and control (80) threads: the device is the clock they answer, and its
    // period's work is a few µs; memory locked); without the privilege it runs as a normal process.
    sched_param sp{};
    sp.sched_priority = 85;
    const bool realtime = sched_setscheduler(0, SCHED_FIFO, &sp) == 0;
    const bool locked = mlockall(MCL_CURRENT | MCL_FUTURE) == 0;
    printJsonLine({{"device", em.devicePath()},
                   {"stage", (o->pty ? "serial:" : "udp:") + em.devicePath()},
                   {"realtime_priority", realtime},
                   {"memory_locked", locked}});
    em.serve([&signals] { return signals.signal() != 0; });
    const stagelink_device& d = em.device();
    printJsonLine({{"stopped_by", SignalStop::name(signals.signal())},
                   {"frames_ok", d.parser.frames_ok},
                   {"crc_errors", d.parser.crc_errors},
                   {"framing_errors", d.parser.framing_errors},
                   {"late_replies", d.late_replies},
                   {"stale_replies", d.stale_replies},
                   {"watchdog_trips", d.watchdog_trips},
                   {"refused_hellos", d.refused_hellos},
                   {"corrupted_frames", em.corruptedFrames()},
                   {"dropped_bytes", em.droppedBytes()},
                   {"drop_started_ns", em.dropStartedNs()},
                   {"watchdog_tripped_ns", em.watchdogTrippedNs()},
                   {"round_trip_max_us", em.timing().roundTripMaxUs},
                   {"round_trips", em.timing().roundTrips},
                   {"round_trips_over_1_period", em.timing().roundTripsOver1Period},
                   {"round_trips_over_2_periods", em.timing().roundTripsOver2Periods},
                   {"tick_late_max_us", em.timing().tickLateMaxUs},
                   {"ticks_late_over_half_period", em.timing().ticksLateOverHalfPeriod}});
    return 0;
  };
}

const bool kRegistered = registerCommand(
    {"stage-emulator", "A StageLink stage device (firmware + simulated plant) on a pty or UDP port", &setup});

}  // namespace
}  // namespace mtp::cli
