#pragma once
// The StageLink device of `mtp stage-emulator`: the firmware's own device code
// (firmware/stagelink/stagelink_device.c) in front of the bench's simulated XYθ plant
// (sim/SimulatedStage: the same physics as `mtp simulate`), on the master side of a
// pseudo-terminal or on a UDP port, with fault injection on the wire.
//
// Per control period k at t_k = t_0 + k·P (absolute waits on the monotonic clock; device_time_us is
// the scheduled t_k, as a board's timer would give): the plant is integrated over (t_{k−1}, t_k]
// with the output of tick k−1, the encoders (motor counts, 1000 per revolution) and the inputs are
// sampled, the device ticks (applies its newest accepted DRIVE, sends ENCODER k) and its output is
// held on the plant for the period. Bytes from the host are fed to the device as they arrive.
//
// Faults: dropRepliesAfterS — from that long after the session's HELLO every byte from the host
// is lost (a cut host → device wire: the device's watchdog must act); delayRepliesMs — host bytes
// reach the device that much later; corruptRatio — each frame, either direction, has one byte
// flipped with that probability (both sides count CRC errors); limitSwitchAtUm — X and Y limit
// switches at ±that distance from home (the device blocks motion into them and reports them).
// UDP: one host at a time (datagrams from another address are ignored while the current host has
// sent something within the last second). Thread: serve() runs on the caller's thread.

#include <array>
#include <atomic>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "mtp/base/Result.h"
#include "mtp/sim/SimulatedStage.h"
#include "stagelink_device.h"

namespace mtp::cli {

/// Settings of the emulated device.
struct StageEmulatorOptions {
  double controlHz = 1000;
  int missedReplyLimit = 3;
  double dropRepliesAfterS = -1;  ///< < 0: never
  double delayRepliesMs = 0;
  double corruptRatio = 0;
  double limitSwitchAtUm = 0;                        ///< 0: no limit switches
  int protocolVersion = STAGELINK_PROTOCOL_VERSION;  ///< what INFO reports (tests of a version mismatch)
  std::uint32_t deviceId = 0x5A6E0001;
  std::uint64_t seed = 1;
};

/// Emulated StageLink device on a pty or a UDP port.
class StageEmulator {
 public:
  /// A pseudo-terminal whose slave (devicePath()) the host opens; error CliErrc::EmulatorOpen.
  static Result<std::unique_ptr<StageEmulator>> openPty(const SimulationTruth& truth, const StageEmulatorOptions& o);
  /// A UDP socket bound to address:port; error CliErrc::EmulatorOpen naming it.
  static Result<std::unique_ptr<StageEmulator>> openUdp(const std::string& address, const std::string& port,
                                                        const SimulationTruth& truth, const StageEmulatorOptions& o);
  ~StageEmulator();
  StageEmulator(const StageEmulator&) = delete;
  StageEmulator& operator=(const StageEmulator&) = delete;

  /// "/dev/pts/N" or "ADDR:PORT" (the port actually bound).
  const std::string& devicePath() const { return path_; }
  /// Runs the device until `stopRequested()` (polled once per period) returns true.
  void serve(const std::function<bool()>& stopRequested);

  const stagelink_device& device() const { return dev_; }
  std::uint64_t droppedBytes() const { return droppedBytes_; }
  std::uint64_t corruptedFrames() const { return corrupted_; }
  /// Monotonic (steady_clock) ns of the first host byte lost to --drop-replies-after, and of the
  /// first watchdog trip (0: none).
  std::int64_t dropStartedNs() const { return dropStartedNs_; }
  std::int64_t watchdogTrippedNs() const { return watchdogTrippedNs_; }

  /// Link timing as this device sees it (its own clock): the round trip from sending ENCODER k to
  /// accepting the DRIVE that answers k, and how late the process woke for its ticks (a board's
  /// timer is never late; a process on a loaded PC can be).
  struct Timing {
    std::int64_t roundTripMaxUs = 0;
    std::uint64_t roundTrips = 0;
    std::uint64_t roundTripsOver1Period = 0;  ///< accepted after the next tick (a late reply)
    std::uint64_t roundTripsOver2Periods = 0;
    std::int64_t tickLateMaxUs = 0;
    std::uint64_t ticksLateOverHalfPeriod = 0;
  };
  const Timing& timing() const { return timing_; }

 private:
  StageEmulator(const SimulationTruth& truth, const StageEmulatorOptions& o);
  void initDevice();
  void receive(std::int64_t untilNs);
  bool readAvailable();  // one non-blocking read into inbound_; false when nothing was there
  void deliver(std::int64_t nowNs);
  void transmit(const std::uint8_t* bytes, std::size_t n);
  void writeDrive(const std::int16_t mv[3], int enable);
  std::uint8_t inputs() const;

  static void halTransmit(void* ctx, const std::uint8_t* bytes, std::size_t n);
  static void halWriteDrive(void* ctx, const std::int16_t mv[3], int enable);

  StageEmulatorOptions o_;
  SimulatedStage stage_;
  stagelink_hal hal_{};
  stagelink_device dev_{};
  int fd_ = -1;
  int slaveFd_ = -1;  // kept open (raw) so that a host closing its side is not a hang-up here
  bool udp_ = false;
  std::vector<std::uint8_t> peer_;  // sockaddr of the current UDP host
  std::int64_t peerSeenNs_ = 0;
  std::string path_;
  std::int64_t sessionStartNs_ = -1;
  std::int64_t nowNs_ = 0;
  struct Pending {
    std::int64_t releaseNs;
    std::vector<std::uint8_t> bytes;
  };
  std::deque<Pending> inbound_;
  std::mt19937_64 rng_;
  std::uint64_t droppedBytes_ = 0;
  std::uint64_t corrupted_ = 0;
  std::int64_t dropStartedNs_ = 0;
  std::int64_t watchdogTrippedNs_ = 0;
  std::array<std::int64_t, 64> sentNs_{};  // send time of ENCODER seq, indexed seq % 64
  std::int64_t periodNs_ = 1'000'000;
  Timing timing_;
};

}  // namespace mtp::cli
