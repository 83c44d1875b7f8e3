#pragma once
// The host side of StageLink (docs/stagelink.md): a StageDriver for a real XYθ stage behind a motion
// board that owns the control clock and the reply watchdog, over a serial device or UDP
// (StageLinkTransport). Frames are built and parsed by the firmware's own C codec
// (firmware/stagelink/stagelink_frame.h).
//
// open(spec): opens the transport, handshakes (HELLO → INFO, resent every 100 ms for up to
// handshakeTimeoutS; a protocol version other than 1 is refused naming the device and both
// versions), clears the faults latched by an earlier session (opening a run is the operator's
// acknowledgement; they stay in handshake().faultsAtConnect), and starts the reader thread.
// The reader turns every ENCODER frame into a tick of clock() (StageLinkClock) and counts frames,
// CRC and framing errors, SEQ gaps and the device's own counters.
//
// StageDriver contract on this link:
//   - read(): the newest ENCODER, counts → µm / rad with counts_per_rev and the axis' output per
//     motor radian (StageLinkOptions::outputPerRad); fault bits from the device status (limit
//     switches, amplifier, watchdog, e-stop input) and Link once the link is lost.
//   - drive(volts): one DRIVE answering the SEQ of the frame read() last returned, volts → mV
//     clamped to the INFO range, ENABLE set; written at once without waiting (the device applies it
//     at its next tick: one period of transport delay, §5).
//   - stop(): the first stop() after driving sends DRIVE with the ESTOP flag (the device zeroes its
//     output on receipt, not at the next tick) followed by a zero DRIVE without ENABLE that keeps
//     the watchdog fed; later stop()s send only the zero DRIVE. The device's FAULT_ESTOP latched by
//     this host's own e-stop is cleared (CLEAR_FAULT) before the next drive(); an e-stop input or a
//     FAULT_ESTOP this host did not cause reports EStopInput.
// A watchdog trip while the loop was not driving (the output was zero and disabled: the host was
// slow between runs) is not reported; the loop's next drive() clears it (counted in
// idleWatchdogTrips). A trip while driving is the fault Watchdog (→ stage_link).
// Idle link: while the loop does not drive (before its first drive(), after a stop()) and has sent
// nothing for 1.5 periods, the reader thread answers each frame with a zero, disabled DRIVE, so
// that opening the device, building a run and the time between runs never trip the watchdog.
// Close (destructor): STOP, then the reader thread ends and the transport closes.
// Threads: drive/read/stop and the clock's waitUntil on the control thread; counters(),
// handshake(), describe() and encoderAt() from any thread; one reader thread inside.

#include <array>
#include <atomic>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "mtp/base/Result.h"
#include "mtp/base/TimedRing.h"
#include "mtp/control/MotorModel.h"
#include "mtp/hw/PriorityInheritanceMutex.h"
#include "mtp/hw/StageDriver.h"
#include "mtp/hw/StageLinkClock.h"
#include "mtp/hw/StageLinkTransport.h"

struct stagelink_parser;  // firmware/stagelink/stagelink_frame.h

namespace mtp {

/// Host-side settings of a StageLink drive.
struct StageLinkOptions {
  /// Axis output per motor radian: µm/rad for the X/Y leadscrews (L_CAM), rad/rad for θ (gearing).
  std::array<double, 3> outputPerRad{kLcamUmPerRad, kLcamUmPerRad, 0.01};
  /// No ENCODER for this many control periods = link lost (50 ms at 1 kHz: a PC on a stock kernel
  /// stalls for tens of ms; the device's own watchdog zeroes the drive after N periods anyway).
  int linkLossPeriods = 50;
  double handshakeTimeoutS = 1.0;  ///< no INFO within this = refused (HwErrc::StageNoAnswer)
};

/// What the device said in its INFO frame (§3), plus the faults it had latched at connection.
struct StageLinkHandshake {
  int protocolVersion = 0;
  std::uint32_t deviceId = 0;
  int axes = 0;
  int missedReplyLimit = 0;  ///< N: the device zeroes the drive on the N-th missed period
  std::uint32_t controlPeriodUs = 0;
  std::array<std::uint32_t, 3> countsPerRev{0, 0, 0};
  std::array<std::int32_t, 3> travelMinCounts{0, 0, 0};
  std::array<std::int32_t, 3> travelMaxCounts{0, 0, 0};
  int voltageMinMv = 0, voltageMaxMv = 0;
  std::uint16_t faultsAtConnect = 0;  ///< STAGELINK_ST_FAULT_* latched before this host cleared them
};

/// Link counters (all since open()).
struct StageLinkCounters {
  std::uint64_t frames = 0;             ///< ENCODER frames received intact
  std::uint64_t seqGaps = 0;            ///< ENCODER frames lost (SEQ jumps), device → host
  std::uint64_t crcErrors = 0;          ///< frames the host dropped for a bad CRC
  std::uint64_t framingErrors = 0;      ///< candidate frames with an unknown type or a wrong length
  std::uint64_t deviceCrcErrors = 0;    ///< frames the device dropped for a bad CRC (host → device)
  std::uint64_t lateReplies = 0;        ///< DRIVEs the device accepted after its next tick (device count)
  std::uint64_t repliesSent = 0;        ///< DRIVE frames written
  std::uint64_t sendErrors = 0;         ///< frames the transport refused (full buffer)
  int missedMax = 0;                    ///< largest run of periods without a reply the device reported
  std::int64_t watchdogSeenNs = 0;      ///< host time of the first frame showing a trip while driving (0: none)
  std::uint64_t idleWatchdogTrips = 0;  ///< watchdog trips while the loop was not driving (cleared)
  /// Host reply time: from the receipt of the ENCODER a drive() answers to its DRIVE's write, µs
  /// (the host's share of the round trip; the rest is the transport's and the device's).
  std::int64_t replyMaxUs = 0;
  std::uint64_t repliesOverPeriod = 0;  ///< drive()s written a period or more after that receipt
};

/// StageLink drive + its device clock.
class StageLinkDriver final : public StageDriver {
 public:
  /// `spec`: "serial:/dev/ttyACM0" or "udp:HOST:PORT" (the profile's hardware.stage). Errors name
  /// the device: HwErrc::StageSpec, HwErrc::StageOpen, HwErrc::StageBusy, HwErrc::StageNotSerial,
  /// HwErrc::StageNoAnswer, HwErrc::StageVersion.
  static Result<std::unique_ptr<StageLinkDriver>> open(const std::string& spec, const StageLinkOptions& options = {});
  /// Over an opened transport (tests, other links).
  static Result<std::unique_ptr<StageLinkDriver>> open(std::unique_ptr<StageLinkTransport> transport,
                                                       const StageLinkOptions& options = {});
  ~StageLinkDriver() override;
  StageLinkDriver(const StageLinkDriver&) = delete;
  StageLinkDriver& operator=(const StageLinkDriver&) = delete;

  Status drive(const std::array<double, 3>& volts) override;
  StageReadout read() const override;
  void stop() override;
  std::string describe() const override;

  /// The clock that paces a run on this device's frames (Pacing::Device).
  BenchClock& clock() { return clock_; }
  const StageLinkHandshake& handshake() const { return handshake_; }
  StageLinkCounters counters() const;
  /// The device's control period, ns.
  std::int64_t periodNs() const { return periodNs_; }
  /// Encoder positions sampled at or before tNs (the newest when tNs is after it, the oldest kept
  /// when before). For a camera model that renders the stage where the device measured it.
  std::array<double, 3> encoderAt(std::int64_t tNs) const;
  /// The newest ENCODER status word (STAGELINK_ST_* bits) and the device's output state.
  std::uint16_t deviceStatus() const;
  /// Emergency stop from any thread (the workbench's e-stop button): a DRIVE with the ESTOP flag at
  /// once, without waiting for the control thread's next tick; the device zeroes its output on
  /// receipt. The FAULT_ESTOP it latches is this host's (not reported, cleared before the next
  /// drive()); until the loop's own stop() follows, drive() sends zero, disabled commands.
  void eStopNow();
  /// Clears every fault the device has latched (its newest status): starting a run or a calibration
  /// on a link that stays open (the workbench's) acknowledges them, as open() does. Control thread,
  /// or any thread while no loop drives.
  void clearFaults();
  /// True once the link is lost (no frame in time, or the device hung up); linkError() says why.
  bool linkLost() const { return lost_.load(); }
  std::string linkError() const;

 private:
  friend class StageLinkClock;
  StageLinkDriver(std::unique_ptr<StageLinkTransport> transport, const StageLinkOptions& options);
  Status handshakeWithDevice();
  void readerThread(std::stop_token st);
  void onEncoder(std::uint16_t seq, const void* encoder, std::int64_t receivedNs);
  void markLost(const std::string& why);
  void sendDrive(std::uint16_t answered, const std::array<std::int16_t, 3>& mv, std::uint8_t flags);
  void sendFrame(const std::uint8_t* bytes, std::size_t n);
  void markLostLocked(const std::string& why);
  ClockWait waitFrame(std::int64_t tNs, std::int64_t periodNs);
  std::int64_t newestFrameNs() const;

  std::unique_ptr<StageLinkTransport> transport_;
  std::unique_ptr<stagelink_parser> parser_;  // the handshake's, then the reader thread's
  StageLinkOptions options_;
  StageLinkHandshake handshake_;
  StageLinkClock clock_{*this};
  std::int64_t periodNs_ = 1'000'000;
  std::array<double, 3> unitPerCount_{1, 1, 1};

  // Reader → control thread state (guarded by mutex_; cv_ signals a new frame or a lost link).
  // Priority inheritance: the vision thread (encoderAt) and the control / reader threads
  // (SCHED_FIFO) share these.
  mutable PriorityInheritanceMutex mutex_;
  std::condition_variable_any cv_;
  bool haveFrame_ = false;
  std::uint16_t lastSeq_ = 0;
  std::uint32_t lastDeviceUs_ = 0;
  std::int64_t deviceUs_ = 0;  // unwrapped device time of the newest frame, µs
  std::int64_t offsetNs_ = 0;  // host monotonic ns = device µs · 1000 + offset
  std::int64_t frameNs_ = 0;   // sample time of the newest frame (host time base)
  std::int64_t lastRxNs_ = 0;  // host time the newest frame was received
  std::array<std::int32_t, 3> counts_{0, 0, 0};
  std::uint16_t status_ = 0;
  std::uint8_t deviceLate_ = 0;  // last late_replies byte (for unwrapping)
  std::uint16_t deviceCrc_ = 0;  // last rx_crc_errors (for unwrapping)
  bool idleTrip_ = false;        // the latched watchdog tripped while the loop was not driving
  bool idleClearSent_ = false;   // its CLEAR_FAULT was sent, no frame without it seen yet
  StageLinkCounters counters_;
  TimedRing<std::array<double, 3>, 4096> history_;
  std::string linkError_;
  std::atomic<bool> lost_{false};

  // Control thread only.
  mutable std::uint16_t readSeq_ = 0;  // SEQ of the frame read() returned (answered by drive())
  mutable std::int64_t readRxNs_ = 0;  // host time that frame was received
  mutable bool clearPending_ = false;  // CLEAR_FAULT sent, no frame without FAULT_ESTOP seen yet
  bool driving_ = false;               // the last command was a drive() (stop() then sends the ESTOP flag)
  bool stopAnswered_ = false;          // stop() answered stopSeq_ with a zero DRIVE
  std::uint16_t stopSeq_ = 0;
  std::atomic<bool> selfEStop_{false};  // this host latched FAULT_ESTOP and has not cleared it
  std::atomic<bool> eStopHeld_{false};  // eStopNow() was sent (any thread); drive() commands zero until stop()

  // Both threads send (the reader answers for an idle host, see readerThread()).
  PriorityInheritanceMutex sendMutex_;
  std::uint16_t txSeq_ = 0;                       // guarded by sendMutex_
  std::atomic<std::int64_t> lastControlTxNs_{0};  // host time of the control thread's last command
  std::atomic<bool> controlDriving_{false};       // its last command was a drive()

  std::atomic<bool> readerGate_{false};  // opened by open() once the reader's priority is set
  std::jthread reader_;
};

/// Parses "serial:PATH" / "udp:HOST:PORT" and opens the transport (errors as StageLinkDriver::open).
Result<std::unique_ptr<StageLinkTransport>> openStageLinkTransport(const std::string& spec);

}  // namespace mtp
