// Output path rules: refuse unexpected targets, publish by rename.
#include "mtp/io/OutputPath.h"
#include "mtp/io/IoErrc.h"

#include <fcntl.h>
#include <stdio.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <random>

namespace mtp {
namespace fs = std::filesystem;

Status checkOutputPath(const fs::path& path, bool overwrite) {
  const std::string name = "'" + path.string() + "'";
  if (path.empty()) return Status::fail(IoErrc::OutputRefused, "no output file named");
  std::error_code ec;
  const fs::file_status link = fs::symlink_status(path, ec);
  if (!fs::exists(link)) return Ok{};
  if (fs::is_symlink(link)) {
    const fs::file_status target = fs::status(path, ec);
    if (!fs::exists(target))
      return Status::fail(IoErrc::OutputRefused,
                          name + " is a symbolic link to a missing file (refused: not followed)");
    if (!fs::is_regular_file(target))
      return Status::fail(IoErrc::OutputRefused, name + " is a symbolic link to something that is not a regular file");
  } else if (fs::is_directory(link)) {
    return Status::fail(IoErrc::OutputRefused, name + " is a directory");
  } else if (!fs::is_regular_file(link)) {
    return Status::fail(IoErrc::OutputRefused, name + " exists and is not a regular file");
  }
  if (!overwrite) return Status::fail(IoErrc::OutputExists, name + " exists (add --overwrite to replace it)");
  return Ok{};
}

namespace {

Status syncFolder(const fs::path& file) {
  fs::path dir = file.parent_path();
  if (dir.empty()) dir = ".";
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return Ok{};  // not fatal: the rename itself is done
  (void)::fsync(fd);
  ::close(fd);
  return Ok{};
}

}  // namespace

Status publishFile(const fs::path& from, const fs::path& to, bool overwrite) {
  const std::string name = "'" + to.string() + "'";
  if (overwrite) {
    if (::rename(from.c_str(), to.c_str()) != 0)
      return Status::fail(IoErrc::OutputWrite, "cannot write " + name + ": " + std::strerror(errno));
    return syncFolder(to);
  }
  if (::renameat2(AT_FDCWD, from.c_str(), AT_FDCWD, to.c_str(), RENAME_NOREPLACE) == 0) return syncFolder(to);
  int err = errno;
  if (err == EINVAL || err == ENOSYS) {
    // File system without RENAME_NOREPLACE: link() refuses an existing name just as well.
    if (::link(from.c_str(), to.c_str()) == 0) {
      ::unlink(from.c_str());
      return syncFolder(to);
    }
    err = errno;
  }
  if (err == EEXIST) return Status::fail(IoErrc::OutputExists, name + " exists (add --overwrite to replace it)");
  return Status::fail(IoErrc::OutputWrite, "cannot write " + name + ": " + std::strerror(err));
}

fs::path temporarySibling(const fs::path& path) {
  static constexpr char kChars[] = "abcdefghijklmnopqrstuvwxyz0123456789";
  std::random_device rd;
  std::mt19937 gen(rd());
  std::uniform_int_distribution<int> pick(0, 35);
  for (;;) {
    std::string suffix;
    for (int i = 0; i < 6; ++i) suffix += kChars[pick(gen)];
    fs::path p = path.parent_path() / ("." + path.filename().string() + ".tmp-" + suffix);
    std::error_code ec;
    if (!fs::exists(fs::symlink_status(p, ec))) return p;
  }
}

bool sameFile(const fs::path& a, const fs::path& b) {
  std::error_code ec;
  return fs::equivalent(a, b, ec) && !ec;
}

}  // namespace mtp
