#pragma once
// A StageLink link over UDP, one frame per datagram: a socket connected to HOST:PORT (IPv4 or
// IPv6, resolved once at open), so only the device's datagrams are received and an ICMP "port
// unreachable" surfaces as a closed link. UDP has no claim of its own: the device (or the
// emulator) serves one host per session. Threads: see StageLinkTransport.h.

#include <memory>

#include "mtp/hw/StageLinkTransport.h"

namespace mtp {

/// UDP datagram transport (owns the socket).
class UdpTransport final : public StageLinkTransport {
 public:
  /// Resolves and connects (error HwErrc::StageOpen naming HOST:PORT and the reason).
  static Result<std::unique_ptr<UdpTransport>> open(const std::string& host, const std::string& port);
  ~UdpTransport() override;
  UdpTransport(const UdpTransport&) = delete;
  UdpTransport& operator=(const UdpTransport&) = delete;

  Status send(const std::uint8_t* bytes, std::size_t n) override;
  Result<std::size_t> receive(std::uint8_t* out, std::size_t capacity, std::int64_t timeoutNs) override;
  void discardInput() override;
  std::string describe() const override { return "udp:" + host_ + ":" + port_; }

 private:
  UdpTransport(int fd, std::string host, std::string port) : fd_(fd), host_(std::move(host)), port_(std::move(port)) {}
  int fd_;
  std::string host_, port_;
};

}  // namespace mtp
