#pragma once
// An output file (CSV, report) written under a temporary name next to its path and renamed to it
// by commit() once complete: readers see the whole file or none, a failed write (disk full, quota,
// I/O error) leaves no truncated file behind. Without commit() the temporary is removed.
// One thread.

#include <filesystem>
#include <memory>
#include <ostream>

#include "mtp/base/Result.h"

namespace mtp {

/// A file written in one piece: create() → stream() … → commit().
class AtomicOutputFile {
 public:
  /// Checks `path` (checkOutputPath) and opens the temporary. Errors IoErrc::OutputExists,
  /// IoErrc::OutputRefused, IoErrc::OutputWrite (message names `path`).
  static Result<AtomicOutputFile> create(const std::filesystem::path& path, bool overwrite);
  AtomicOutputFile(AtomicOutputFile&&) noexcept;
  AtomicOutputFile& operator=(AtomicOutputFile&&) noexcept;
  ~AtomicOutputFile();  ///< Removes the temporary unless committed.

  /// Where to write (binary, C locale as set by the caller).
  std::ostream& stream();
  /// False once a write failed (checked cheaply by long writers, e.g. every tick).
  bool good() const;
  /// Flushes, syncs and renames the temporary to the path (replacing it only with `overwrite`).
  /// Error IoErrc::OutputWrite naming the path and the cause (e.g. "No space left on device").
  Status commit();
  const std::filesystem::path& path() const;

 private:
  struct Impl;
  explicit AtomicOutputFile(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace mtp
