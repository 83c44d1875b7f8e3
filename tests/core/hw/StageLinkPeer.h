#pragma once
// A StageLink device for the driver's tests: the firmware's own device code
// (firmware/stagelink/stagelink_device.c) on the master side of a pseudo-terminal or on a UDP
// socket, ticked by its own thread at a fixed period, with a trivial plant (each enabled period
// moves an axis by mv / 100 counts) and switches the test flips: inputs, lost host bytes, skipped
// or corrupted ENCODER frames, a paused clock, an unplugged pty. Every tick is logged (what the
// device output and reported) for the assertions.
// The device clock (HAL time_us, ENCODER device_time_us) is the host's steady clock since the
// peer started, in µs: deviceUs(hostNs) maps a host time onto it exactly. Like a board's own CPU
// (and `mtp stage-emulator`), the peer's thread runs SCHED_FIFO (priority 70, below the host's
// reader and control threads) when the process may; otherwise at normal priority.
#include <arpa/inet.h>
#include <fcntl.h>
#include <poll.h>
#include <pty.h>
#include <sys/socket.h>
#include <termios.h>
#include <unistd.h>

#include <pthread.h>
#include <sched.h>

#include <atomic>
#include <chrono>
#include <cstring>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "mtp/hw/StageLinkDriver.h"

extern "C" {
#include "stagelink_device.h"
}

namespace mtp::test {

inline std::int64_t peerNowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

class StageLinkPeer {
 public:
  struct Tick {
    std::uint16_t seq = 0;  // SEQ of the ENCODER sent at this tick
    std::array<std::int16_t, 3> mv{0, 0, 0};
    int enabled = 0;
    std::uint16_t status = 0;
    std::uint16_t appliedSeq = 0;
    std::int64_t hostNs = 0;  // when the tick ran
  };

  // Switches (any thread).
  std::atomic<std::uint8_t> inputs{0};
  std::atomic<bool> dropHostBytes{false};  // bytes from the host are lost (a cut wire)
  std::atomic<int> skipFrames{0};          // the next N ENCODER frames are not sent
  std::atomic<int> corruptFrames{0};       // the next N ENCODER frames get one payload bit flipped
  std::atomic<bool> paused{false};         // no ticks (the device hangs, the link stays open)

  /// Pty peer; `version`: what INFO reports; period in µs; N: the watchdog's missed-reply limit.
  /// The defaults are tolerant of a loaded test machine (20 ms without a reply).
  static std::unique_ptr<StageLinkPeer> pty(std::uint32_t periodUs = 2000, int version = 1, int watchdog = 10) {
    std::unique_ptr<StageLinkPeer> p(new StageLinkPeer(periodUs, version, watchdog));
    termios raw{};
    cfmakeraw(&raw);
    char name[256] = {0};
    if (openpty(&p->fd_, &p->slave_, name, &raw, nullptr) != 0) return nullptr;
    (void)fcntl(p->fd_, F_SETFL, fcntl(p->fd_, F_GETFL) | O_NONBLOCK);
    p->path_ = name;
    p->start();
    return p;
  }
  /// UDP peer on 127.0.0.1 (an ephemeral port).
  static std::unique_ptr<StageLinkPeer> udp(std::uint32_t periodUs = 2000, int watchdog = 10) {
    std::unique_ptr<StageLinkPeer> p(new StageLinkPeer(periodUs, 1, watchdog));
    p->udp_ = true;
    p->fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (p->fd_ < 0 || ::bind(p->fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) return nullptr;
    socklen_t len = sizeof a;
    (void)getsockname(p->fd_, reinterpret_cast<sockaddr*>(&a), &len);
    p->path_ = "127.0.0.1:" + std::to_string(ntohs(a.sin_port));
    p->start();
    return p;
  }
  ~StageLinkPeer() {
    thread_.request_stop();
    if (thread_.joinable()) thread_.join();
    unplug();
    if (slave_ >= 0) ::close(slave_);
  }

  /// "serial:/dev/pts/N" or "udp:127.0.0.1:PORT".
  std::string spec() const { return (udp_ ? "udp:" : "serial:") + path_; }
  const std::string& path() const { return path_; }
  /// The device is unplugged: its side of the link closes (the host sees a hang-up).
  void unplug() {
    std::lock_guard<std::mutex> l(mutex_);
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
    if (slave_ >= 0) ::close(slave_);
    slave_ = -1;
  }
  std::vector<Tick> log() const {
    std::lock_guard<std::mutex> l(mutex_);
    return log_;
  }
  stagelink_device device() const {
    std::lock_guard<std::mutex> l(mutex_);
    return dev_;
  }
  /// The device clock (µs, as time_us and device_time_us) at host steady-clock time hostNs.
  std::int64_t deviceUs(std::int64_t hostNs) const { return (hostNs - t0_) / 1000; }
  std::uint32_t periodUs() const { return periodUs_; }
  /// The peer's thread got SCHED_FIFO.
  bool realtime() const { return realtime_.load(); }

 private:
  StageLinkPeer(std::uint32_t periodUs, int version, int watchdog) : periodUs_(periodUs) {
    hal_.ctx = this;
    hal_.write_drive = nullptr;
    hal_.time_us = [](void* c) {
      return static_cast<std::uint32_t>(static_cast<StageLinkPeer*>(c)->deviceUs(peerNowNs()));
    };
    hal_.transmit = [](void* c, const std::uint8_t* b, std::size_t n) { static_cast<StageLinkPeer*>(c)->send(b, n); };
    stagelink_info info{};
    info.device_id = 0xC0FFEE01;
    info.axes = 3;
    info.missed_reply_limit = static_cast<std::uint8_t>(watchdog);
    info.control_period_us = periodUs;
    for (std::size_t a = 0; a < 3; ++a) {
      info.counts_per_rev[a] = 1000;
      info.travel_min_counts[a] = -100000;
      info.travel_max_counts[a] = 100000;
    }
    info.voltage_min_mv = -10000;
    info.voltage_max_mv = 10000;
    stagelink_device_init(&dev_, &hal_, &info);
    dev_.info.protocol_version = static_cast<std::uint16_t>(version);
  }
  void start() {
    t0_ = peerNowNs();
    thread_ = std::jthread([this](std::stop_token st) { run(st); });
  }
  // Called under mutex_ (from tick / rx).
  void send(const std::uint8_t* b, std::size_t n) {
    std::uint8_t f[STAGELINK_MAX_FRAME];
    std::memcpy(f, b, n);
    if (f[1] == STAGELINK_TYPE_ENCODER) {
      if (skipFrames > 0) {
        --skipFrames;
        return;
      }
      if (corruptFrames > 0) {
        --corruptFrames;
        f[STAGELINK_HEADER_SIZE + 4] ^= 0x10;  // a payload byte: a CRC error, never a framing error
      }
    }
    if (fd_ < 0) return;
    if (udp_) {
      if (peerLen_ > 0) (void)::sendto(fd_, f, n, 0, reinterpret_cast<sockaddr*>(&peer_), peerLen_);
    } else {
      (void)::write(fd_, f, n);
    }
  }
  void run(std::stop_token st) {
    sched_param sp{};
    sp.sched_priority = 70;
    realtime_ = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp) == 0;
    const std::int64_t period = static_cast<std::int64_t>(periodUs_) * 1000;
    const std::int64_t t0 = t0_;
    std::int64_t k = 0;
    std::uint8_t buf[512];
    while (!st.stop_requested()) {
      const std::int64_t due = t0 + k * period;
      // Receive until the tick is due.
      while (true) {
        const std::int64_t now = peerNowNs();
        // Due (or woken late): still take what the host sent meanwhile, as a UART interrupt would
        // have, before ticking.
        const bool tickDue = now >= due;
        int fd;
        {
          std::lock_guard<std::mutex> l(mutex_);
          fd = fd_;
        }
        if (fd < 0) {
          if (!tickDue) std::this_thread::sleep_for(std::chrono::nanoseconds(due - now));
          break;
        }
        pollfd p{fd, POLLIN, 0};
        const timespec ts{0, tickDue ? 0L : static_cast<long>(due - now)};
        if (ppoll(&p, 1, &ts, nullptr) <= 0 || !(p.revents & POLLIN)) {
          if (tickDue) break;
          if (p.revents & POLLHUP) std::this_thread::sleep_for(std::chrono::nanoseconds(due - now));
          continue;
        }
        std::lock_guard<std::mutex> l(mutex_);
        if (fd_ < 0) continue;
        ssize_t n;
        if (udp_) {
          peerLen_ = sizeof peer_;
          n = ::recvfrom(fd_, buf, sizeof buf, 0, reinterpret_cast<sockaddr*>(&peer_), &peerLen_);
        } else {
          n = ::read(fd_, buf, sizeof buf);
        }
        if (n <= 0 || dropHostBytes) continue;
        for (ssize_t i = 0; i < n; ++i) (void)stagelink_device_rx_byte(&dev_, buf[i]);
      }
      // Like a board's timer, a late tick never bunches up: the periods it missed are skipped.
      const std::int64_t late = (peerNowNs() - t0) / period;
      if (late > k) k = late;
      if (paused) {
        ++k;
        continue;
      }
      std::lock_guard<std::mutex> l(mutex_);
      stagelink_sample s{};
      s.time_us = static_cast<std::uint32_t>(k * periodUs_);
      for (std::size_t a = 0; a < 3; ++a) {
        if (dev_.output_enabled) plant_[a] += dev_.output_mv[a] / 100;
        s.counts[a] = plant_[a];
      }
      s.inputs = inputs;
      const bool streaming = dev_.state == STAGELINK_STATE_STREAMING;
      stagelink_device_tick(&dev_, &s);
      if (streaming)
        log_.push_back(Tick{dev_.last_sent_seq,
                            {dev_.output_mv[0], dev_.output_mv[1], dev_.output_mv[2]},
                            dev_.output_enabled,
                            dev_.status,
                            static_cast<std::uint16_t>(dev_.have_drive ? dev_.drive.answered_seq : 0),
                            peerNowNs()});
      ++k;
    }
  }

  std::uint32_t periodUs_;
  std::int64_t t0_ = 0;  // host steady-clock ns of device time 0
  std::atomic<bool> realtime_{false};
  stagelink_hal hal_{};
  stagelink_device dev_{};
  std::array<std::int32_t, 3> plant_{0, 0, 0};
  int fd_ = -1;
  int slave_ = -1;  // kept open so that the master sees no hang-up between hosts
  bool udp_ = false;
  sockaddr_storage peer_{};
  socklen_t peerLen_ = 0;
  std::string path_;
  mutable std::mutex mutex_;
  std::vector<Tick> log_;
  std::jthread thread_;
};

/// The real StageLinkDriver on `peer`, with a link-loss time a loaded test machine cannot reach;
/// null (and a test failure) when it does not open.
inline std::shared_ptr<StageLinkDriver> connectDriver(const StageLinkPeer& peer) {
  StageLinkOptions o;
  o.linkLossPeriods = 200;
  auto d = StageLinkDriver::open(peer.spec(), o);
  EXPECT_TRUE(d.ok()) << (d.ok() ? "" : d.error().message);
  return d.ok() ? std::shared_ptr<StageLinkDriver>(std::move(d).value()) : nullptr;
}

}  // namespace mtp::test
