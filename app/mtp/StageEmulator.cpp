#include "StageEmulator.h"
#include "CliErrc.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netdb.h>
#include <poll.h>
#include <pty.h>
#include <sys/socket.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>

namespace mtp::cli {
namespace {

std::int64_t monoNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

SimulationTruth emulatorTruth(SimulationTruth t, const StageEmulatorOptions& o) {
  t.controlPeriodS = 1.0 / o.controlHz;
  t.limitXUm = 0;  // the device's limit switch inputs replace the simulation's own
  t.limitYUm = 0;
  return t;
}

}  // namespace

StageEmulator::StageEmulator(const SimulationTruth& truth, const StageEmulatorOptions& o)
    : o_(o), stage_(emulatorTruth(truth, o)), rng_(o.seed) {}

StageEmulator::~StageEmulator() {
  if (fd_ >= 0) ::close(fd_);
  if (slaveFd_ >= 0) ::close(slaveFd_);
}

void StageEmulator::initDevice() {
  hal_.ctx = this;
  hal_.time_us = nullptr;  // the sample is built by serve()
  hal_.read_encoders = nullptr;
  hal_.read_inputs = nullptr;
  hal_.write_drive = &StageEmulator::halWriteDrive;
  hal_.transmit = &StageEmulator::halTransmit;
  stagelink_info info{};
  info.device_id = o_.deviceId;
  info.axes = 3;
  info.missed_reply_limit = static_cast<std::uint8_t>(o_.missedReplyLimit);
  info.control_period_us = static_cast<std::uint32_t>(std::lround(1e6 / o_.controlHz));
  const XYThetaStageParams& p = stage_.plant().params();
  const AxisPlantParams* axes[3] = {&p.x, &p.y, &p.theta};
  for (std::size_t a = 0; a < 3; ++a) {
    info.counts_per_rev[a] = static_cast<std::uint32_t>(std::lround(axes[a]->encoder.countsPerRev));
    info.travel_min_counts[a] = INT32_MIN;
    info.travel_max_counts[a] = INT32_MAX;
  }
  // The simulated amplifiers saturate at ±saturationV: the device's command range is the same.
  info.voltage_max_mv = static_cast<std::int16_t>(std::lround(p.x.saturationV * 1000));
  info.voltage_min_mv = static_cast<std::int16_t>(-info.voltage_max_mv);
  stagelink_device_init(&dev_, &hal_, &info);
  dev_.info.protocol_version = static_cast<std::uint16_t>(o_.protocolVersion);
}

Result<std::unique_ptr<StageEmulator>> StageEmulator::openPty(const SimulationTruth& truth,
                                                              const StageEmulatorOptions& o) {
  std::unique_ptr<StageEmulator> e(new StageEmulator(truth, o));
  termios raw{};
  cfmakeraw(&raw);
  raw.c_cc[VMIN] = 1;
  raw.c_cc[VTIME] = 0;
  char name[256] = {0};
  if (openpty(&e->fd_, &e->slaveFd_, name, &raw, nullptr) != 0)
    return Error{CliErrc::EmulatorOpen, std::string("cannot open a pseudo-terminal: ") + std::strerror(errno)};
  (void)fcntl(e->fd_, F_SETFL, fcntl(e->fd_, F_GETFL) | O_NONBLOCK);
  (void)fcntl(e->fd_, F_SETFD, FD_CLOEXEC);
  (void)fcntl(e->slaveFd_, F_SETFD, FD_CLOEXEC);
  e->path_ = name;
  e->initDevice();
  return e;
}

Result<std::unique_ptr<StageEmulator>> StageEmulator::openUdp(const std::string& address, const std::string& port,
                                                              const SimulationTruth& truth,
                                                              const StageEmulatorOptions& o) {
  std::unique_ptr<StageEmulator> e(new StageEmulator(truth, o));
  e->udp_ = true;
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_DGRAM;
  hints.ai_flags = AI_PASSIVE | AI_NUMERICSERV;
  std::string host = address;
  if (host.size() > 2 && host.front() == '[' && host.back() == ']') host = host.substr(1, host.size() - 2);
  addrinfo* res = nullptr;
  if (const int r = getaddrinfo(host.c_str(), port.c_str(), &hints, &res); r != 0)
    return Error{CliErrc::EmulatorOpen, "cannot resolve '" + address + ":" + port + "': " + gai_strerror(r)};
  std::string reason = "no address";
  for (addrinfo* a = res; a && e->fd_ < 0; a = a->ai_next) {
    const int fd = ::socket(a->ai_family, a->ai_socktype | SOCK_NONBLOCK | SOCK_CLOEXEC, a->ai_protocol);
    if (fd < 0) {
      reason = std::strerror(errno);
      continue;
    }
    if (::bind(fd, a->ai_addr, a->ai_addrlen) != 0) {
      reason = std::strerror(errno);
      ::close(fd);
      continue;
    }
    e->fd_ = fd;
  }
  freeaddrinfo(res);
  if (e->fd_ < 0) return Error{CliErrc::EmulatorOpen, "cannot bind UDP " + address + ":" + port + ": " + reason};
  sockaddr_storage ss{};
  socklen_t len = sizeof ss;
  (void)getsockname(e->fd_, reinterpret_cast<sockaddr*>(&ss), &len);
  char h[NI_MAXHOST], s[NI_MAXSERV];
  if (getnameinfo(reinterpret_cast<sockaddr*>(&ss), len, h, sizeof h, s, sizeof s, NI_NUMERICHOST | NI_NUMERICSERV) ==
      0)
    e->path_ = (ss.ss_family == AF_INET6 ? "[" + std::string(h) + "]" : std::string(h)) + ":" + s;
  else
    e->path_ = address + ":" + port;
  e->initDevice();
  return e;
}

void StageEmulator::halTransmit(void* ctx, const std::uint8_t* bytes, std::size_t n) {
  static_cast<StageEmulator*>(ctx)->transmit(bytes, n);
}

void StageEmulator::halWriteDrive(void* ctx, const std::int16_t mv[3], int enable) {
  static_cast<StageEmulator*>(ctx)->writeDrive(mv, enable);
}

void StageEmulator::writeDrive(const std::int16_t mv[3], int enable) {
  // The amplifiers: disabled = 0 V (the motor brakes on its back-EMF).
  if (!enable) {
    stage_.stop();
    return;
  }
  (void)stage_.drive({mv[0] * 1e-3, mv[1] * 1e-3, mv[2] * 1e-3});
}

void StageEmulator::transmit(const std::uint8_t* bytes, std::size_t n) {
  std::uint8_t frame[STAGELINK_MAX_FRAME];
  if (n > sizeof frame) return;
  std::memcpy(frame, bytes, n);
  if (o_.corruptRatio > 0 && std::uniform_real_distribution<double>(0, 1)(rng_) < o_.corruptRatio) {
    frame[1 + rng_() % (n - 1)] ^= static_cast<std::uint8_t>(1u << (rng_() % 8));
    ++corrupted_;
  }
  if (udp_) {
    if (peer_.empty()) return;
    (void)::sendto(fd_, frame, n, 0, reinterpret_cast<const sockaddr*>(peer_.data()),
                   static_cast<socklen_t>(peer_.size()));
  } else {
    (void)::write(fd_, frame, n);  // non-blocking: with no host reading, frames are dropped
  }
}

std::uint8_t StageEmulator::inputs() const {
  if (o_.limitSwitchAtUm <= 0) return 0;
  const Pose2 n = stage_.plant().nominalPose();
  std::uint8_t in = 0;
  if (n.x > o_.limitSwitchAtUm) in |= STAGELINK_IN_LIMIT_X_POS;
  if (n.x < -o_.limitSwitchAtUm) in |= STAGELINK_IN_LIMIT_X_NEG;
  if (n.y > o_.limitSwitchAtUm) in |= STAGELINK_IN_LIMIT_Y_POS;
  if (n.y < -o_.limitSwitchAtUm) in |= STAGELINK_IN_LIMIT_Y_NEG;
  return in;
}

void StageEmulator::receive(std::int64_t untilNs) {
  while (true) {
    const std::int64_t now = monoNs();
    if (now >= untilNs) {
      // The tick is due (or this process woke late): first take what the host has sent meanwhile,
      // as a board's UART interrupt would have, so that a reply that arrived in time is not
      // counted missed because the emulator was not scheduled.
      while (readAvailable()) {
      }
      deliver(monoNs());
      return;
    }
    deliver(now);
    std::int64_t wake = untilNs;
    if (!inbound_.empty()) wake = std::min(wake, inbound_.front().releaseNs);
    const std::int64_t dt = std::max<std::int64_t>(0, wake - now);
    const timespec ts{static_cast<time_t>(dt / 1'000'000'000), static_cast<long>(dt % 1'000'000'000)};
    pollfd p{fd_, POLLIN, 0};
    const int r = ppoll(&p, 1, &ts, nullptr);
    if (r <= 0 || !(p.revents & POLLIN)) {
      // No host on the pty's other side reads as a hang-up: wait out the period instead.
      if (r > 0) {
        const std::int64_t left = std::max<std::int64_t>(0, wake - monoNs());
        const timespec s{static_cast<time_t>(left / 1'000'000'000), static_cast<long>(left % 1'000'000'000)};
        clock_nanosleep(CLOCK_MONOTONIC, 0, &s, nullptr);
      }
      continue;
    }
    (void)readAvailable();
  }
}

bool StageEmulator::readAvailable() {
  std::uint8_t buf[1024];
  ssize_t n;
  if (udp_) {
    sockaddr_storage from{};
    socklen_t len = sizeof from;
    n = ::recvfrom(fd_, buf, sizeof buf, 0, reinterpret_cast<sockaddr*>(&from), &len);
    if (n <= 0) return false;
    const auto* f = reinterpret_cast<const std::uint8_t*>(&from);
    const std::vector<std::uint8_t> addr(f, f + len);
    const std::int64_t t = monoNs();
    if (!peer_.empty() && addr != peer_ && t - peerSeenNs_ < 1'000'000'000) return true;  // another host: ignored
    peer_ = addr;
    peerSeenNs_ = t;
  } else {
    n = ::read(fd_, buf, sizeof buf);  // non-blocking
    if (n <= 0) return false;
  }
  std::vector<std::uint8_t> bytes(buf, buf + n);
  if (o_.corruptRatio > 0 && std::uniform_real_distribution<double>(0, 1)(rng_) < o_.corruptRatio) {
    bytes[rng_() % bytes.size()] ^= static_cast<std::uint8_t>(1u << (rng_() % 8));
    ++corrupted_;
  }
  inbound_.push_back({monoNs() + static_cast<std::int64_t>(o_.delayRepliesMs * 1e6), std::move(bytes)});
  return true;
}

void StageEmulator::deliver(std::int64_t nowNs) {
  while (!inbound_.empty() && inbound_.front().releaseNs <= nowNs) {
    const bool cut = o_.dropRepliesAfterS >= 0 && sessionStartNs_ >= 0 &&
                     nowNs - sessionStartNs_ >= static_cast<std::int64_t>(o_.dropRepliesAfterS * 1e9);
    for (std::uint8_t b : inbound_.front().bytes) {
      if (cut) {
        if (droppedBytes_++ == 0) dropStartedNs_ = nowNs;
        continue;
      }
      const bool hadDrive = dev_.have_drive != 0;
      const std::uint16_t hadSeq = dev_.drive.answered_seq;
      const std::uint8_t type = stagelink_device_rx_byte(&dev_, b);
      if (type == STAGELINK_TYPE_HELLO && sessionStartNs_ < 0) sessionStartNs_ = nowNs;
      // A DRIVE accepted (it replaced the held command): its round trip from the ENCODER it answers.
      if (type == STAGELINK_TYPE_DRIVE && dev_.have_drive && (!hadDrive || dev_.drive.answered_seq != hadSeq)) {
        const std::int64_t rt = monoNs() - sentNs_[dev_.drive.answered_seq % sentNs_.size()];
        timing_.roundTripMaxUs = std::max<std::int64_t>(timing_.roundTripMaxUs, rt / 1000);
        timing_.roundTrips += 1;
        if (rt > periodNs_) timing_.roundTripsOver1Period += 1;
        if (rt > 2 * periodNs_) timing_.roundTripsOver2Periods += 1;
      }
    }
    inbound_.pop_front();
  }
}

void StageEmulator::serve(const std::function<bool()>& stopRequested) {
  const std::int64_t period = static_cast<std::int64_t>(std::llround(1e9 / o_.controlHz));
  periodNs_ = period;
  const std::int64_t t0 = monoNs();
  std::int64_t k = 0;
  while (!stopRequested()) {
    const std::int64_t tk = t0 + k * period;
    receive(tk);
    // A late wake-up (the emulator is a process on a loaded PC, not a timer): the plant still
    // integrates every period with the held output, the device ticks once, at the newest period.
    const std::int64_t now = monoNs();
    const std::int64_t lateNs = now - tk;  // past the scheduled tick
    std::int64_t kNow = k;
    if (now - t0 >= (k + 1) * period) kNow = (now - t0) / period;
    for (std::int64_t j = k; j <= kNow; ++j)
      if (j > 0) stage_.advance();
    k = kNow;
    stagelink_sample s{};
    s.time_us = static_cast<std::uint32_t>(static_cast<std::uint64_t>(k * period / 1000) & 0xFFFFFFFFu);
    const auto counts = stage_.plant().encoderCounts();
    for (std::size_t a = 0; a < 3; ++a) s.counts[a] = static_cast<std::int32_t>(counts[a]);
    s.inputs = inputs();
    const std::uint32_t trips = dev_.watchdog_trips;
    timing_.tickLateMaxUs = std::max<std::int64_t>(timing_.tickLateMaxUs, lateNs / 1000);
    if (lateNs > period / 2) timing_.ticksLateOverHalfPeriod += 1;
    stagelink_device_tick(&dev_, &s);
    if (dev_.state == STAGELINK_STATE_STREAMING) sentNs_[dev_.last_sent_seq % sentNs_.size()] = monoNs();
    if (dev_.watchdog_trips != trips && watchdogTrippedNs_ == 0) watchdogTrippedNs_ = monoNs();
    ++k;
  }
}

}  // namespace mtp::cli
