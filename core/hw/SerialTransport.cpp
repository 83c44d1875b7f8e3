#include "mtp/hw/SerialTransport.h"
#include "mtp/hw/HwErrc.h"

#include <fcntl.h>
#include <poll.h>
#include <sys/file.h>
#include <sys/ioctl.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace mtp {
namespace {

std::string why() { return std::strerror(errno); }

timespec toTimespec(std::int64_t ns) {
  if (ns < 0) ns = 0;
  return timespec{static_cast<time_t>(ns / 1'000'000'000), static_cast<long>(ns % 1'000'000'000)};
}

}  // namespace

Result<std::unique_ptr<SerialTransport>> SerialTransport::open(const std::string& path) {
  const std::string name = "serial device '" + path + "'";
  const int fd = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    if (errno == EBUSY)
      return Error{HwErrc::StageBusy, name +
                                          " is in exclusive use by another program (TIOCEXCL): another host is "
                                          "connected to this stage"};
    return Error{HwErrc::StageOpen, "cannot open " + name + ": " + why()};
  }
  if (!isatty(fd)) {
    ::close(fd);
    return Error{HwErrc::StageNotSerial, name + " is not a serial (terminal) device"};
  }
  // The claim: a second host (another mtp, a GUI) is refused while this one holds the device.
  if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const bool busy = errno == EWOULDBLOCK;
    const std::string reason = why();
    ::close(fd);
    if (busy) return Error{HwErrc::StageBusy, name + " is in use by another host (locked): close it there first"};
    return Error{HwErrc::StageOpen, "cannot lock " + name + ": " + reason};
  }
  (void)ioctl(fd, TIOCEXCL);  // further open()s fail with EBUSY (except with CAP_SYS_ADMIN)
  termios t{};
  if (tcgetattr(fd, &t) != 0) {
    const std::string reason = why();
    ::close(fd);
    return Error{HwErrc::StageOpen, "cannot read the line settings of " + name + ": " + reason};
  }
  cfmakeraw(&t);
  t.c_cflag |= CLOCAL | CREAD;
  t.c_cflag &= ~static_cast<tcflag_t>(CRTSCTS | CSTOPB | PARENB);
  t.c_iflag &= ~static_cast<tcflag_t>(IXON | IXOFF | IXANY);
  t.c_cc[VMIN] = 1;
  t.c_cc[VTIME] = 0;
  (void)cfsetispeed(&t, B921600);  // a UART's rate; USB CDC-ACM and ptys ignore it
  (void)cfsetospeed(&t, B921600);
  if (tcsetattr(fd, TCSANOW, &t) != 0) {
    const std::string reason = why();
    ::close(fd);
    return Error{HwErrc::StageOpen, "cannot set raw mode on " + name + ": " + reason};
  }
  (void)tcflush(fd, TCIOFLUSH);
  return std::unique_ptr<SerialTransport>(new SerialTransport(fd, path));
}

SerialTransport::~SerialTransport() {
  if (fd_ >= 0) {
    (void)ioctl(fd_, TIOCNXCL);
    ::close(fd_);  // releases the flock
  }
}

Status SerialTransport::send(const std::uint8_t* bytes, std::size_t n) {
  const ssize_t w = ::write(fd_, bytes, n);
  if (w == static_cast<ssize_t>(n)) return Ok{};
  if (w < 0 && (errno == EIO || errno == ENXIO || errno == ENODEV))
    return Error{HwErrc::StageLinkClosed, "serial device '" + path_ + "' is gone: " + why()};
  if (w < 0 && errno != EAGAIN && errno != EWOULDBLOCK)
    return Error{HwErrc::StageLinkSend, "write to serial device '" + path_ + "' failed: " + why()};
  return Error{HwErrc::StageLinkSend, "serial device '" + path_ + "' output buffer is full: frame dropped"};
}

Result<std::size_t> SerialTransport::receive(std::uint8_t* out, std::size_t capacity, std::int64_t timeoutNs) {
  pollfd p{fd_, POLLIN, 0};
  const timespec ts = toTimespec(timeoutNs);
  const int r = ppoll(&p, 1, &ts, nullptr);
  if (r < 0) return std::size_t{0};  // EINTR: the caller loops
  if (r == 0) return std::size_t{0};
  if (!(p.revents & POLLIN) && (p.revents & (POLLHUP | POLLERR | POLLNVAL)))
    return Error{HwErrc::StageLinkClosed, "serial device '" + path_ + "' hung up (unplugged, or the device closed it)"};
  const ssize_t n = ::read(fd_, out, capacity);
  if (n > 0) return static_cast<std::size_t>(n);
  if (n == 0 || errno == EIO || errno == ENXIO || errno == ENODEV)
    return Error{HwErrc::StageLinkClosed, "serial device '" + path_ + "' hung up (unplugged, or the device closed it)"};
  return std::size_t{0};
}

void SerialTransport::discardInput() { (void)tcflush(fd_, TCIFLUSH); }

}  // namespace mtp
