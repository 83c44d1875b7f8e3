#include "mtp/hw/UdpTransport.h"
#include "mtp/hw/HwErrc.h"

#include <netdb.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace mtp {

Result<std::unique_ptr<UdpTransport>> UdpTransport::open(const std::string& host, const std::string& port) {
  const std::string name = "udp:" + host + ":" + port;
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_DGRAM;
  addrinfo* res = nullptr;
  // Brackets of an IPv6 literal ("udp:[::1]:9000") are not part of the address.
  std::string h = host;
  if (h.size() > 2 && h.front() == '[' && h.back() == ']') h = h.substr(1, h.size() - 2);
  if (const int e = getaddrinfo(h.c_str(), port.c_str(), &hints, &res); e != 0)
    return Error{HwErrc::StageOpen, "cannot resolve " + name + ": " + gai_strerror(e)};
  std::string reason = "no address";
  int fd = -1;
  for (addrinfo* a = res; a; a = a->ai_next) {
    fd = ::socket(a->ai_family, a->ai_socktype | SOCK_CLOEXEC | SOCK_NONBLOCK, a->ai_protocol);
    if (fd < 0) {
      reason = std::strerror(errno);
      continue;
    }
    if (::connect(fd, a->ai_addr, a->ai_addrlen) == 0) break;
    reason = std::strerror(errno);
    ::close(fd);
    fd = -1;
  }
  freeaddrinfo(res);
  if (fd < 0) return Error{HwErrc::StageOpen, "cannot open " + name + ": " + reason};
  return std::unique_ptr<UdpTransport>(new UdpTransport(fd, host, port));
}

UdpTransport::~UdpTransport() {
  if (fd_ >= 0) ::close(fd_);
}

Status UdpTransport::send(const std::uint8_t* bytes, std::size_t n) {
  const ssize_t w = ::send(fd_, bytes, n, 0);
  if (w == static_cast<ssize_t>(n)) return Ok{};
  if (w < 0 && errno == ECONNREFUSED)
    return Error{HwErrc::StageLinkClosed, describe() + " refused the datagram: no device listens there"};
  return Error{HwErrc::StageLinkSend, "send to " + describe() + " failed: " + std::strerror(errno)};
}

Result<std::size_t> UdpTransport::receive(std::uint8_t* out, std::size_t capacity, std::int64_t timeoutNs) {
  pollfd p{fd_, POLLIN, 0};
  if (timeoutNs < 0) timeoutNs = 0;
  const timespec ts{static_cast<time_t>(timeoutNs / 1'000'000'000), static_cast<long>(timeoutNs % 1'000'000'000)};
  if (ppoll(&p, 1, &ts, nullptr) <= 0) return std::size_t{0};
  const ssize_t n = ::recv(fd_, out, capacity, 0);
  if (n > 0) return static_cast<std::size_t>(n);
  if (n < 0 && errno == ECONNREFUSED)
    return Error{HwErrc::StageLinkClosed,
                 describe() + " is unreachable: no device listens there (ICMP port unreachable)"};
  return std::size_t{0};
}

void UdpTransport::discardInput() {
  std::uint8_t buf[256];
  while (::recv(fd_, buf, sizeof buf, MSG_DONTWAIT) > 0) {
  }
}

}  // namespace mtp
