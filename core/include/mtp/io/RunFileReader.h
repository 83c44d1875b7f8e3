#pragma once
// Reads a run file (.mtprun) strictly read-only: the file's bytes and mtime never change, so a
// report can be made from a run that is still being written, or from an archived one.
// Not thread-safe: one reader per thread.

#include <filesystem>
#include <functional>
#include <memory>
#include <vector>

#include "mtp/base/Result.h"
#include "mtp/io/RunRecords.h"

namespace mtp {

/// Read-only view of one .mtprun file.
class RunFileReader {
 public:
  /// Opens `path` read-only. Errors (code, message naming the path):
  /// IoErrc::RunFileMissing, IoErrc::RunFileNotSqlite (not a database / damaged header),
  /// IoErrc::RunFileForeign (SQLite but not an MTP run), IoErrc::RunFileNewer (schema too new),
  /// IoErrc::RunFileDamaged (corrupt pages, missing tables).
  static Result<RunFileReader> open(const std::filesystem::path& path);

  RunFileReader(RunFileReader&&) noexcept;
  RunFileReader& operator=(RunFileReader&&) noexcept;
  ~RunFileReader();

  /// Status (Running only while a writer holds the run's lock, RunFileWriter::isLive(); else
  /// Interrupted), counts, times.
  const RunFileSummary& summary() const;
  const RunProvenance& provenance() const;
  /// Time series in the order written. Error IoErrc::RunFileDamaged when pages are unreadable.
  Result<std::vector<TickRecord>> ticks() const;
  Result<std::vector<FrameRecord>> frames() const;
  /// Streams the ticks (frames) in the order written, one record at a time, so that the memory
  /// used does not grow with the run's length; `visit` returns false to stop early. Error
  /// IoErrc::RunFileDamaged when pages are unreadable.
  Status forEachTick(const std::function<bool(const TickRecord&)>& visit) const;
  Status forEachFrame(const std::function<bool(const FrameRecord&)>& visit) const;
  Result<std::vector<TargetRecord>> targets() const;
  Result<std::vector<EventRecord>> events() const;

 private:
  struct Impl;
  explicit RunFileReader(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace mtp
