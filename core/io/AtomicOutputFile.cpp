// AtomicOutputFile: temporary sibling + rename on commit.
#include "mtp/io/AtomicOutputFile.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ostream>
#include <streambuf>
#include <vector>

#include "mtp/io/IoErrc.h"
#include "mtp/io/OutputPath.h"

namespace mtp {
namespace fs = std::filesystem;

namespace {

/// A buffered stream buffer over a file descriptor that keeps the errno of the first failed write
/// (std::filebuf forgets why it failed).
class FdBuf : public std::streambuf {
 public:
  explicit FdBuf(int fd) : fd_(fd), buf_(1 << 16) { setp(buf_.data(), buf_.data() + buf_.size()); }
  ~FdBuf() override { closeFd(); }
  int error() const { return errno_; }
  /// Writes out the buffer, syncs and closes; false (error() set) on failure.
  bool finish() {
    if (sync() != 0) return false;
    if (fd_ >= 0 && ::fsync(fd_) != 0) errno_ = errno;
    if (!closeFd() && errno_ == 0) errno_ = errno;
    return errno_ == 0;
  }

 protected:
  int_type overflow(int_type c) override {
    if (!drain()) return traits_type::eof();
    if (!traits_type::eq_int_type(c, traits_type::eof())) {
      *pptr() = traits_type::to_char_type(c);
      pbump(1);
    }
    return traits_type::not_eof(c);
  }
  int sync() override { return drain() ? 0 : -1; }

 private:
  bool drain() {
    if (errno_ != 0) return false;
    const char* p = pbase();
    while (p < pptr()) {
      const ssize_t n = ::write(fd_, p, static_cast<std::size_t>(pptr() - p));
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {
        errno_ = n < 0 ? errno : EIO;
        return false;
      }
      p += n;
    }
    setp(buf_.data(), buf_.data() + buf_.size());
    return true;
  }
  bool closeFd() {
    if (fd_ < 0) return true;
    const int rc = ::close(fd_);
    fd_ = -1;
    return rc == 0;
  }
  int fd_;
  std::vector<char> buf_;
  int errno_ = 0;
};

}  // namespace

struct AtomicOutputFile::Impl {
  fs::path path;
  fs::path temp;
  bool overwrite = false;
  bool committed = false;
  std::unique_ptr<FdBuf> buf;
  std::unique_ptr<std::ostream> out;
  int lastErrno = 0;
  ~Impl() {
    if (committed) return;
    out.reset();
    buf.reset();
    std::error_code ec;
    fs::remove(temp, ec);
  }
  Error writeError(const std::string& what) const {
    const int e = lastErrno;
    return Error{IoErrc::OutputWrite, "cannot write '" + path.string() + "': " + what +
                                          (e != 0 ? std::string(" (") + std::strerror(e) + ")" : std::string())};
  }
};

AtomicOutputFile::AtomicOutputFile(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
AtomicOutputFile::AtomicOutputFile(AtomicOutputFile&&) noexcept = default;
AtomicOutputFile& AtomicOutputFile::operator=(AtomicOutputFile&&) noexcept = default;
AtomicOutputFile::~AtomicOutputFile() = default;

Result<AtomicOutputFile> AtomicOutputFile::create(const fs::path& path, bool overwrite) {
  if (Status st = checkOutputPath(path, overwrite); !st.ok()) return st.error();
  auto impl = std::make_unique<Impl>();
  impl->path = path;
  impl->overwrite = overwrite;
  impl->temp = temporarySibling(path);
  const int fd = ::open(impl->temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) {
    impl->lastErrno = errno;
    return impl->writeError("cannot create a file in its folder");
  }
  impl->buf = std::make_unique<FdBuf>(fd);
  impl->out = std::make_unique<std::ostream>(impl->buf.get());
  return AtomicOutputFile(std::move(impl));
}

std::ostream& AtomicOutputFile::stream() { return *impl_->out; }
bool AtomicOutputFile::good() const { return impl_->out->good(); }
const fs::path& AtomicOutputFile::path() const { return impl_->path; }

Status AtomicOutputFile::commit() {
  Impl& m = *impl_;
  if (m.committed) return Ok{};
  // Data on disk (synced) before the name points at it: no empty file after a power loss.
  if (!m.out->good() || !m.buf->finish()) {
    m.lastErrno = m.buf->error();
    return m.writeError("write failed");
  }
  if (Status st = publishFile(m.temp, m.path, m.overwrite); !st.ok()) return st;
  m.committed = true;
  return Ok{};
}

}  // namespace mtp
