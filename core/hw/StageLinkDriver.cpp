#include "mtp/hw/StageLinkDriver.h"

#include <pthread.h>
#include <sched.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "mtp/hw/HwErrc.h"
#include "mtp/hw/SerialTransport.h"
#include "mtp/hw/UdpTransport.h"
#include "stagelink_frame.h"

namespace mtp {
namespace {

constexpr double kTwoPi = 6.28318530717958647692;

std::int64_t monoNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

std::string hex32(std::uint32_t v) {
  char b[16];
  std::snprintf(b, sizeof b, "0x%08X", v);
  return b;
}

std::uint32_t bit(StageFault f) { return static_cast<std::uint32_t>(f); }

}  // namespace

Result<std::unique_ptr<StageLinkTransport>> openStageLinkTransport(const std::string& spec) {
  const std::string forms = " (expected \"serial:/ABSOLUTE/DEVICE\" or \"udp:HOST:PORT\")";
  if (spec.rfind("serial:", 0) == 0) {
    const std::string path = spec.substr(7);
    if (path.size() < 2 || path[0] != '/')
      return Error{HwErrc::StageSpec, "stage '" + spec + "': the serial device is not an absolute path" + forms};
    auto t = SerialTransport::open(path);
    if (!t.ok()) return t.error();
    return std::unique_ptr<StageLinkTransport>(std::move(t).value());
  }
  if (spec.rfind("udp:", 0) == 0) {
    const std::string rest = spec.substr(4);
    const auto colon = rest.rfind(':');
    if (colon == std::string::npos || colon == 0 || colon + 1 == rest.size())
      return Error{HwErrc::StageSpec, "stage '" + spec + "' names no host or no port" + forms};
    const std::string port = rest.substr(colon + 1);
    if (port.size() > 5 || !std::all_of(port.begin(), port.end(), [](char c) { return c >= '0' && c <= '9'; }) ||
        std::stoi(port) < 1 || std::stoi(port) > 65535)
      return Error{HwErrc::StageSpec, "stage '" + spec + "': port '" + port + "' is not in 1..65535" + forms};
    auto t = UdpTransport::open(rest.substr(0, colon), port);
    if (!t.ok()) return t.error();
    return std::unique_ptr<StageLinkTransport>(std::move(t).value());
  }
  return Error{HwErrc::StageSpec, "unknown stage '" + spec + "'" + forms};
}

StageLinkDriver::StageLinkDriver(std::unique_ptr<StageLinkTransport> transport, const StageLinkOptions& options)
    : transport_(std::move(transport)), parser_(std::make_unique<stagelink_parser>()), options_(options) {
  stagelink_parser_init(parser_.get());
}

Result<std::unique_ptr<StageLinkDriver>> StageLinkDriver::open(const std::string& spec,
                                                               const StageLinkOptions& options) {
  auto t = openStageLinkTransport(spec);
  if (!t.ok()) return t.error();
  return open(std::move(t).value(), options);
}

Result<std::unique_ptr<StageLinkDriver>> StageLinkDriver::open(std::unique_ptr<StageLinkTransport> transport,
                                                               const StageLinkOptions& options) {
  if (!transport) return Error{HwErrc::StageOpen, "no StageLink transport given"};
  if (options.linkLossPeriods < 1)
    return Error{HwErrc::BadConfig, "StageLink link-loss time must be at least one period"};
  std::unique_ptr<StageLinkDriver> d(new StageLinkDriver(std::move(transport), options));
  // A refused device is left idle: the destructor sends STOP.
  if (Status h = d->handshakeWithDevice(); !h.ok()) return h.error();
  // The reader is the loop's clock source: just below the control thread (RunSession asks 80),
  // when the process may (no privilege: it stays a normal thread). It waits at its gate until it
  // has that priority: its first idle answers must not wait for a loaded machine's normal
  // scheduling (the device's watchdog counts them).
  d->reader_ = std::jthread([p = d.get()](std::stop_token st) {
    p->readerGate_.wait(false);
    p->readerThread(st);
  });
  sched_param sp{};
  sp.sched_priority = 79;
  (void)pthread_setschedparam(d->reader_.native_handle(), SCHED_FIFO, &sp);
  d->readerGate_ = true;
  d->readerGate_.notify_all();
  return d;
}

Status StageLinkDriver::handshakeWithDevice() {
  const std::string dev = transport_->describe();
  transport_->discardInput();
  stagelink_parser& parser = *parser_;
  stagelink_frame frame;
  std::uint8_t buf[512];
  std::uint8_t out[STAGELINK_MAX_FRAME];
  const std::int64_t start = monoNs();
  const std::int64_t deadline = start + static_cast<std::int64_t>(options_.handshakeTimeoutS * 1e9);
  std::int64_t resendAt = 0;
  std::uint16_t helloSeq = 0x5A00;
  bool haveInfo = false;
  bool streaming = false;  // the first ENCODER came
  while (monoNs() < deadline) {
    if (!haveInfo && monoNs() >= resendAt) {
      ++helloSeq;
      stagelink_hello hello{STAGELINK_PROTOCOL_VERSION};
      const std::size_t n = stagelink_build_hello(out, sizeof out, helloSeq, &hello);
      if (Status s = transport_->send(out, n); !s.ok() && s.error().code == HwErrc::StageLinkClosed) return s;
      resendAt = monoNs() + 100'000'000;
    }
    auto r = transport_->receive(buf, sizeof buf, 10'000'000);
    if (!r.ok()) return r.error();
    for (std::size_t i = 0; i < *r; ++i) {
      if (!stagelink_parser_push(&parser, buf[i], &frame)) continue;
      if (frame.type == STAGELINK_TYPE_INFO && frame.seq == helloSeq && !haveInfo) {
        stagelink_info info;
        stagelink_decode_info(frame.payload, &info);
        if (info.protocol_version != STAGELINK_PROTOCOL_VERSION)
          return Error{HwErrc::StageVersion, "StageLink device " + hex32(info.device_id) + " on " + dev +
                                                 " speaks protocol version " + std::to_string(info.protocol_version) +
                                                 ", this host speaks version " +
                                                 std::to_string(STAGELINK_PROTOCOL_VERSION) + ": refused"};
        if (info.axes < 1 || info.axes > 3 || info.control_period_us == 0 || info.voltage_min_mv >= info.voltage_max_mv)
          return Error{HwErrc::StageInfo,
                       "StageLink device " + hex32(info.device_id) + " on " + dev +
                           " reports an impossible configuration (axes " + std::to_string(info.axes) + ", period " +
                           std::to_string(info.control_period_us) + " µs, voltage " +
                           std::to_string(info.voltage_min_mv) + ".." + std::to_string(info.voltage_max_mv) + " mV)"};
        for (std::size_t a = 0; a < 3; ++a)
          if (a < info.axes && info.counts_per_rev[a] == 0)
            return Error{HwErrc::StageInfo, "StageLink device " + hex32(info.device_id) + " on " + dev +
                                                " reports 0 counts "
                                                "per revolution on axis " +
                                                std::to_string(a)};
        StageLinkHandshake& h = handshake_;
        h.protocolVersion = info.protocol_version;
        h.deviceId = info.device_id;
        h.axes = info.axes;
        h.missedReplyLimit = info.missed_reply_limit;
        h.controlPeriodUs = info.control_period_us;
        for (std::size_t a = 0; a < 3; ++a) {
          h.countsPerRev[a] = info.counts_per_rev[a];
          h.travelMinCounts[a] = info.travel_min_counts[a];
          h.travelMaxCounts[a] = info.travel_max_counts[a];
          unitPerCount_[a] =
              info.counts_per_rev[a] > 0 ? options_.outputPerRad[a] * kTwoPi / info.counts_per_rev[a] : 0;
        }
        h.voltageMinMv = info.voltage_min_mv;
        h.voltageMaxMv = info.voltage_max_mv;
        periodNs_ = static_cast<std::int64_t>(info.control_period_us) * 1000;
        haveInfo = true;
      } else if (frame.type == STAGELINK_TYPE_ENCODER && haveInfo && streaming) {
        stagelink_encoder e;  // frames after the first one in the same read: answered too
        stagelink_decode_encoder(frame.payload, &e);
        onEncoder(frame.seq, &e, monoNs());
        sendDrive(frame.seq, {0, 0, 0}, 0);
      } else if (frame.type == STAGELINK_TYPE_ENCODER && haveInfo) {
        // The session's first sample: the time base, and the faults an earlier session left.
        streaming = true;
        stagelink_encoder e;
        stagelink_decode_encoder(frame.payload, &e);
        onEncoder(frame.seq, &e, monoNs());
        handshake_.faultsAtConnect = static_cast<std::uint16_t>(e.status & STAGELINK_ST_FAULT_MASK);
        if (handshake_.faultsAtConnect != 0) {
          stagelink_clear_fault c{handshake_.faultsAtConnect};
          const std::size_t n = stagelink_build_clear_fault(out, sizeof out, 0, &c);
          (void)transport_->send(out, n);
          clearPending_ = true;
        }
        // Answer it (zero, disabled) so that the watchdog starts fed.
        sendDrive(frame.seq, {0, 0, 0}, 0);
      }
    }
    if (streaming) {
      // The reader thread goes on with the same parser (a frame may be half-way in it).
      std::lock_guard<PriorityInheritanceMutex> lock(mutex_);
      counters_.crcErrors += parser.crc_errors;
      counters_.framingErrors += parser.framing_errors;
      return Ok{};
    }
  }
  if (haveInfo)
    return Error{HwErrc::StageNoAnswer, "StageLink device " + hex32(handshake_.deviceId) + " on " + dev +
                                            " answered HELLO but sent no ENCODER frame"};
  return Error{HwErrc::StageNoAnswer, "no StageLink device answered on " + dev + " within " +
                                          std::to_string(static_cast<int>(options_.handshakeTimeoutS * 1000)) +
                                          " ms (no INFO frame: wrong device, not powered, or serving another host)"};
}

StageLinkDriver::~StageLinkDriver() {
  reader_.request_stop();
  if (reader_.joinable()) reader_.join();
  std::uint8_t f[STAGELINK_MAX_FRAME];
  std::lock_guard<PriorityInheritanceMutex> lock(sendMutex_);
  const std::size_t n = stagelink_build_stop(f, sizeof f, txSeq_++);
  if (transport_) (void)transport_->send(f, n);
}

void StageLinkDriver::readerThread(std::stop_token st) {
  stagelink_parser& parser = *parser_;
  stagelink_frame frame;
  std::uint8_t buf[512];
  std::uint32_t crcSeen = parser.crc_errors, framingSeen = parser.framing_errors;
  const std::int64_t lossNs = options_.linkLossPeriods * periodNs_;
  while (!st.stop_requested()) {
    auto r = transport_->receive(buf, sizeof buf, std::min<std::int64_t>(periodNs_, 20'000'000));
    const std::int64_t now = monoNs();
    if (!r.ok()) {
      std::lock_guard<PriorityInheritanceMutex> lock(mutex_);
      markLostLocked(r.error().message);
      return;
    }
    for (std::size_t i = 0; i < *r; ++i) {
      if (!stagelink_parser_push(&parser, buf[i], &frame)) continue;
      if (frame.type != STAGELINK_TYPE_ENCODER) continue;  // INFO of a resent HELLO
      stagelink_encoder e;
      stagelink_decode_encoder(frame.payload, &e);
      onEncoder(frame.seq, &e, now);
      // A host whose loop is not driving (before a run, after its stop(), between runs) still
      // answers, with a zero, disabled DRIVE, so that the device's watchdog stays fed. Never while
      // the loop drives: a late loop then gets the device's hold and, N periods on, its watchdog.
      if (!controlDriving_.load() && now - lastControlTxNs_.load() > periodNs_ + periodNs_ / 2)
        sendDrive(frame.seq, {0, 0, 0}, 0);
    }
    std::lock_guard<PriorityInheritanceMutex> lock(mutex_);
    counters_.crcErrors += parser.crc_errors - crcSeen;
    counters_.framingErrors += parser.framing_errors - framingSeen;
    crcSeen = parser.crc_errors;
    framingSeen = parser.framing_errors;
    if (!lost_ && now - lastRxNs_ > lossNs)
      markLostLocked("no frame from " + transport_->describe() + " for " + std::to_string((now - lastRxNs_) / 1000) +
                     " µs (link loss after " + std::to_string(options_.linkLossPeriods) + " periods)");
  }
}

void StageLinkDriver::onEncoder(std::uint16_t seq, const void* encoder, std::int64_t receivedNs) {
  const auto& e = *static_cast<const stagelink_encoder*>(encoder);
  std::lock_guard<PriorityInheritanceMutex> lock(mutex_);
  if (haveFrame_) {
    const auto gap = static_cast<std::uint16_t>(seq - lastSeq_ - 1u);
    if (gap >= 0x8000u) return;  // a duplicate or a reordered datagram: older than the newest
    counters_.seqGaps += gap;
    deviceUs_ += static_cast<std::uint32_t>(e.device_time_us - lastDeviceUs_);
    counters_.lateReplies += static_cast<std::uint8_t>(e.late_replies - deviceLate_);
    counters_.deviceCrcErrors += static_cast<std::uint16_t>(e.rx_crc_errors - deviceCrc_);
  } else {
    deviceUs_ = e.device_time_us;
    offsetNs_ = receivedNs - deviceUs_ * 1000;
  }
  haveFrame_ = true;
  lastSeq_ = seq;
  lastDeviceUs_ = e.device_time_us;
  deviceLate_ = e.late_replies;
  deviceCrc_ = e.rx_crc_errors;
  frameNs_ = deviceUs_ * 1000 + offsetNs_;
  lastRxNs_ = receivedNs;
  for (std::size_t a = 0; a < 3; ++a) counts_[a] = e.counts[a];
  // A watchdog trip while the loop was not driving (zero, disabled output: the host was slow
  // between runs, e.g. while the process locked its memory) has no motion to stop: the loop's next
  // drive() clears it. A trip while driving is the link fault it is meant to be.
  const bool tripped = (e.status & STAGELINK_ST_FAULT_WATCHDOG) && !(status_ & STAGELINK_ST_FAULT_WATCHDOG);
  if (tripped && !controlDriving_.load()) {
    idleTrip_ = true;
    counters_.idleWatchdogTrips += 1;
  } else if (tripped && counters_.watchdogSeenNs == 0) {
    counters_.watchdogSeenNs = receivedNs;
  }
  if (!(e.status & STAGELINK_ST_FAULT_WATCHDOG) && !idleClearSent_) idleTrip_ = false;
  if (!(e.status & STAGELINK_ST_FAULT_WATCHDOG)) idleClearSent_ = false;
  status_ = e.status;
  counters_.frames += 1;
  counters_.missedMax = std::max<int>(counters_.missedMax, e.missed_replies);
  history_.push(frameNs_,
                {counts_[0] * unitPerCount_[0], counts_[1] * unitPerCount_[1], counts_[2] * unitPerCount_[2]});
  cv_.notify_all();
}

void StageLinkDriver::markLostLocked(const std::string& why) {
  if (lost_) return;
  linkError_ = why;
  lost_ = true;
  cv_.notify_all();
}

void StageLinkDriver::sendFrame(const std::uint8_t* bytes, std::size_t n) {
  Status s = transport_->send(bytes, n);
  std::lock_guard<PriorityInheritanceMutex> lock(mutex_);
  if (s.ok()) return;
  if (s.error().code == HwErrc::StageLinkClosed)
    markLostLocked(s.error().message);
  else
    counters_.sendErrors += 1;
}

void StageLinkDriver::sendDrive(std::uint16_t answered, const std::array<std::int16_t, 3>& mv, std::uint8_t flags) {
  stagelink_drive d{};
  d.answered_seq = answered;
  for (std::size_t a = 0; a < 3; ++a) d.voltage_mv[a] = mv[a];
  d.flags = flags;
  std::uint8_t f[STAGELINK_MAX_FRAME];
  std::lock_guard<PriorityInheritanceMutex> lock(sendMutex_);
  const std::size_t n = stagelink_build_drive(f, sizeof f, txSeq_++, &d);
  sendFrame(f, n);
  std::lock_guard<PriorityInheritanceMutex> c(mutex_);
  counters_.repliesSent += 1;
}

Status StageLinkDriver::drive(const std::array<double, 3>& volts) {
  for (double v : volts)
    if (!std::isfinite(v)) {
      stop();
      return Status::fail(HwErrc::BadDrive, "drive voltage is not finite: the StageLink stage was stopped");
    }
  lastControlTxNs_ = monoNs();
  if (eStopHeld_) {
    // An e-stop was sent from another thread and the loop has not stopped yet: nothing but zero
    // (and no CLEAR_FAULT) until its stop().
    sendDrive(readSeq_, {0, 0, 0}, 0);
    return Ok{};
  }
  std::uint8_t f[STAGELINK_MAX_FRAME];
  bool clearIdleTrip = false;
  {
    std::lock_guard<PriorityInheritanceMutex> lock(mutex_);
    if (idleTrip_ && !idleClearSent_) clearIdleTrip = idleClearSent_ = true;
  }
  if (clearIdleTrip) {
    stagelink_clear_fault c{STAGELINK_ST_FAULT_WATCHDOG};
    std::lock_guard<PriorityInheritanceMutex> lock(sendMutex_);
    sendFrame(f, stagelink_build_clear_fault(f, sizeof f, txSeq_++, &c));
  }
  if (selfEStop_) {
    // This host's own e-stop is over (the loop drives again): clear it, then command.
    stagelink_clear_fault c{STAGELINK_ST_FAULT_ESTOP};
    std::lock_guard<PriorityInheritanceMutex> lock(sendMutex_);
    sendFrame(f, stagelink_build_clear_fault(f, sizeof f, txSeq_++, &c));
    selfEStop_ = false;
    clearPending_ = true;
  }
  std::array<std::int16_t, 3> mv{0, 0, 0};
  for (std::size_t a = 0; a < 3; ++a) {
    const double m = std::clamp(std::round(volts[a] * 1000.0), static_cast<double>(handshake_.voltageMinMv),
                                static_cast<double>(handshake_.voltageMaxMv));
    mv[a] = static_cast<std::int16_t>(m);
  }
  controlDriving_ = true;
  stopAnswered_ = false;
  sendDrive(readSeq_, mv, STAGELINK_DRIVE_ENABLE);
  driving_ = true;
  const std::int64_t replyNs = monoNs() - readRxNs_;
  std::lock_guard<PriorityInheritanceMutex> lock(mutex_);
  counters_.replyMaxUs = std::max<std::int64_t>(counters_.replyMaxUs, replyNs / 1000);
  if (replyNs >= periodNs_) counters_.repliesOverPeriod += 1;
  return Ok{};
}

void StageLinkDriver::stop() {
  lastControlTxNs_ = monoNs();
  if (driving_) {
    // E-stop: the device zeroes its output on receipt of this frame, whatever its SEQ.
    sendDrive(readSeq_, {0, 0, 0}, STAGELINK_DRIVE_ESTOP);
    selfEStop_ = true;
    driving_ = false;
  }
  // Zero and disabled, once per frame: it keeps the watchdog fed (a second answer to the same frame
  // would only be refused as stale).
  if (!stopAnswered_ || stopSeq_ != readSeq_) sendDrive(readSeq_, {0, 0, 0}, 0);
  stopAnswered_ = true;
  stopSeq_ = readSeq_;
  controlDriving_ = false;
  if (eStopHeld_.exchange(false)) selfEStop_ = true;  // eStopNow()'s FAULT_ESTOP is this host's
}

StageReadout StageLinkDriver::read() const {
  std::array<std::int32_t, 3> counts;
  std::uint16_t st;
  bool idleTrip;
  {
    std::lock_guard<PriorityInheritanceMutex> lock(mutex_);
    counts = counts_;
    st = status_;
    idleTrip = idleTrip_;
    readSeq_ = lastSeq_;
    readRxNs_ = lastRxNs_;
  }
  StageReadout r;
  for (std::size_t a = 0; a < 3; ++a) r.encoder[a] = counts[a] * unitPerCount_[a];
  if (st & (STAGELINK_ST_LIMIT_X_NEG | STAGELINK_ST_LIMIT_X_POS)) r.faults |= bit(StageFault::LimitX);
  if (st & (STAGELINK_ST_LIMIT_Y_NEG | STAGELINK_ST_LIMIT_Y_POS)) r.faults |= bit(StageFault::LimitY);
  if (st & (STAGELINK_ST_LIMIT_T_NEG | STAGELINK_ST_LIMIT_T_POS)) r.faults |= bit(StageFault::LimitTheta);
  if (st & (STAGELINK_ST_AMP_FAULT_IN | STAGELINK_ST_FAULT_AMPLIFIER)) r.faults |= bit(StageFault::Amplifier);
  if ((st & STAGELINK_ST_FAULT_WATCHDOG) && !idleTrip) r.faults |= bit(StageFault::Watchdog);
  if (st & STAGELINK_ST_ESTOP_IN) r.faults |= bit(StageFault::EStopInput);
  if (!(st & STAGELINK_ST_FAULT_ESTOP)) clearPending_ = false;
  if ((st & STAGELINK_ST_FAULT_ESTOP) && !selfEStop_ && !eStopHeld_ && !clearPending_)
    r.faults |= bit(StageFault::EStopInput);
  if (lost_) r.faults |= bit(StageFault::Link);
  return r;
}

void StageLinkDriver::eStopNow() {
  std::uint16_t seq = 0;
  {
    std::lock_guard<PriorityInheritanceMutex> lock(mutex_);
    seq = lastSeq_;  // the ESTOP flag acts whatever SEQ it answers
  }
  eStopHeld_ = true;
  sendDrive(seq, {0, 0, 0}, STAGELINK_DRIVE_ESTOP);
}

void StageLinkDriver::clearFaults() {
  std::uint16_t latched = 0;
  {
    std::lock_guard<PriorityInheritanceMutex> lock(mutex_);
    latched = static_cast<std::uint16_t>(status_ & STAGELINK_ST_FAULT_MASK);
    // Cleared as an idle trip is: not reported until a frame without it (onEncoder).
    if (latched & STAGELINK_ST_FAULT_WATCHDOG) idleTrip_ = idleClearSent_ = true;
  }
  if (latched == 0) return;
  std::uint8_t f[STAGELINK_MAX_FRAME];
  stagelink_clear_fault c{latched};
  {
    std::lock_guard<PriorityInheritanceMutex> lock(sendMutex_);
    sendFrame(f, stagelink_build_clear_fault(f, sizeof f, txSeq_++, &c));
  }
  if (latched & STAGELINK_ST_FAULT_ESTOP) {
    selfEStop_ = false;
    clearPending_ = true;  // FAULT_ESTOP is ours until a frame without it
  }
}

std::string StageLinkDriver::describe() const {
  return "StageLink device " + hex32(handshake_.deviceId) + " on " + transport_->describe() + " (protocol " +
         std::to_string(handshake_.protocolVersion) + ", " + std::to_string(handshake_.axes) + " axes, " +
         std::to_string(handshake_.controlPeriodUs) + " µs period, watchdog " +
         std::to_string(handshake_.missedReplyLimit) + " periods)";
}

StageLinkCounters StageLinkDriver::counters() const {
  std::lock_guard<PriorityInheritanceMutex> lock(mutex_);
  return counters_;
}

std::array<double, 3> StageLinkDriver::encoderAt(std::int64_t tNs) const {
  std::lock_guard<PriorityInheritanceMutex> lock(mutex_);
  if (auto p = history_.at(tNs)) return *p;
  // Before the kept history: the oldest is the best there is; after it: the newest.
  return history_.latest().value_or(std::array<double, 3>{0, 0, 0});
}

std::uint16_t StageLinkDriver::deviceStatus() const {
  std::lock_guard<PriorityInheritanceMutex> lock(mutex_);
  return status_;
}

std::string StageLinkDriver::linkError() const {
  std::lock_guard<PriorityInheritanceMutex> lock(mutex_);
  return linkError_;
}

std::int64_t StageLinkDriver::newestFrameNs() const {
  std::lock_guard<PriorityInheritanceMutex> lock(mutex_);
  return frameNs_;
}

ClockWait StageLinkDriver::waitFrame(std::int64_t tNs, std::int64_t periodNs) {
  std::unique_lock<PriorityInheritanceMutex> lock(mutex_);
  const std::int64_t half = periodNs / 2;
  const std::int64_t lossNs = options_.linkLossPeriods * periodNs_;
  while (true) {
    if (lost_) return ClockWait{frameNs_, 0, true};
    if (haveFrame_ && frameNs_ >= tNs - half) break;
    const std::int64_t deadline = lastRxNs_ + lossNs;
    if (monoNs() >= deadline) {
      markLostLocked("no frame from " + transport_->describe() + " for " + std::to_string(options_.linkLossPeriods) +
                     " periods (link loss)");
      return ClockWait{frameNs_, 0, true};
    }
    cv_.wait_until(lock, std::chrono::steady_clock::time_point(std::chrono::nanoseconds(deadline)));
  }
  const std::int64_t missed = frameNs_ > tNs + half ? (frameNs_ - tNs + half) / periodNs : 0;
  return ClockWait{frameNs_, missed, false};
}

}  // namespace mtp
