#pragma once
// Tests that open network sockets run in a private network namespace with its own loopback
// (unshare(CLONE_NEWNET) + lo up; root only), so that nothing reaches the real network. The
// calling process (one test per process under ctest) stays in that namespace.
#include <net/if.h>
#include <sched.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>

namespace mtp::test {

/// Enters the namespace and brings lo up; false with `why` set when it cannot (not root, no
/// namespaces): the caller skips.
inline bool enterPrivateNetwork(std::string& why) {
  if (geteuid() != 0) {
    why = "needs root for a private network namespace (unshare CLONE_NEWNET)";
    return false;
  }
  if (unshare(CLONE_NEWNET) != 0) {
    why = std::string("unshare(CLONE_NEWNET) failed: ") + std::strerror(errno);
    return false;
  }
  const int s = ::socket(AF_INET, SOCK_DGRAM, 0);
  ifreq ifr{};
  std::strncpy(ifr.ifr_name, "lo", IFNAMSIZ - 1);
  bool up = s >= 0 && ioctl(s, SIOCGIFFLAGS, &ifr) == 0;
  ifr.ifr_flags |= IFF_UP;
  up = up && ioctl(s, SIOCSIFFLAGS, &ifr) == 0;
  if (s >= 0) ::close(s);
  if (!up) why = "cannot bring up lo in the private namespace";
  return up;
}

}  // namespace mtp::test
