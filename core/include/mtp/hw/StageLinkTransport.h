#pragma once
// The byte link under a StageLink drive (docs/stagelink.md §1): a serial device (SerialTransport)
// or one frame per UDP datagram (UdpTransport). The protocol needs no chunking, so a transport
// only moves bytes. Threads: one reader thread calls receive(), one control thread calls send();
// the two may run at the same time (a full-duplex descriptor).

#include <cstddef>
#include <cstdint>
#include <string>

#include "mtp/base/Result.h"

namespace mtp {

/// A full-duplex byte link to a StageLink device.
class StageLinkTransport {
 public:
  virtual ~StageLinkTransport() = default;
  /// Queues one whole frame without waiting (a full buffer is an error HwErrc::StageLinkSend, the frame
  /// dropped); error HwErrc::StageLinkClosed when the device is gone.
  virtual Status send(const std::uint8_t* bytes, std::size_t n) = 0;
  /// Waits at most timeoutNs for bytes and reads up to `capacity` of them: the count, 0 on timeout;
  /// error HwErrc::StageLinkClosed naming the device when it hung up (unplugged, emulator gone).
  virtual Result<std::size_t> receive(std::uint8_t* out, std::size_t capacity, std::int64_t timeoutNs) = 0;
  /// Drops bytes received but not read yet (stale frames of an earlier session).
  virtual void discardInput() = 0;
  /// "serial:/dev/ttyACM0" or "udp:HOST:PORT", as opened.
  virtual std::string describe() const = 0;
};

}  // namespace mtp
