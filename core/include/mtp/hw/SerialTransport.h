#pragma once
// A StageLink link on a serial device (/dev/ttyACM*, /dev/ttyUSB*, a pseudo-terminal): POSIX
// termios raw mode (cfmakeraw, 8N1, VMIN 1 / VTIME 0, no flow control, 921 600 baud where the
// line has a rate), and an exclusive claim — flock(LOCK_EX) on the device node plus TIOCEXCL — so
// a second host opening the same device is refused (HwErrc::StageBusy) instead of stealing frames.
// Threads: see StageLinkTransport.h.

#include <memory>

#include "mtp/hw/StageLinkTransport.h"

namespace mtp {

/// Serial device transport (owns the descriptor; closing releases the claim).
class SerialTransport final : public StageLinkTransport {
 public:
  /// Opens `path` (error HwErrc::StageOpen naming it and the system's reason, HwErrc::StageNotSerial when it
  /// is not a terminal device, HwErrc::StageBusy when another process holds it).
  static Result<std::unique_ptr<SerialTransport>> open(const std::string& path);
  ~SerialTransport() override;
  SerialTransport(const SerialTransport&) = delete;
  SerialTransport& operator=(const SerialTransport&) = delete;

  Status send(const std::uint8_t* bytes, std::size_t n) override;
  Result<std::size_t> receive(std::uint8_t* out, std::size_t capacity, std::int64_t timeoutNs) override;
  void discardInput() override;
  std::string describe() const override { return "serial:" + path_; }

 private:
  SerialTransport(int fd, std::string path) : fd_(fd), path_(std::move(path)) {}
  int fd_;
  std::string path_;
};

}  // namespace mtp
