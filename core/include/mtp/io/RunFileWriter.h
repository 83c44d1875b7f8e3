#pragma once
// Writes one run file (.mtprun: SQLite, WAL mode) *during* a run.
//
// Threading: append*() may be called from any thread (control at 1 kHz, vision, host/display)
// and never touch the disk: they move the record into an in-memory batch under a short mutex
// (no I/O, no waiting on SQLite). A writer thread owned by this object wakes every
// commit interval (default 50 ms, always ≤ 100 ms), takes the batch and inserts it in one
// transaction, then commits. After a crash or kill -9, everything up to the last commit is
// readable and the run reads as interrupted (status "running" + writer gone).
// open()/flush()/finish() are for the thread that owns the writer; they block on the disk.
//
// Files: the run file is created complete (schema, provenance) under a temporary name in its folder
// and renamed into place, so its path never holds a half-made file. While the run is live, the
// writer holds an exclusive flock() on "RUN-wal" (created before the rename): that lock, not a PID,
// tells a live run from a crashed one (isLive()); the kernel drops it when the process dies.
// Write errors: the first failed commit (disk full, I/O error, a lock held by another process past
// the busy timeout) stops recording and is visible at once through failed(); finish() then records
// status failed with that error as the reason. A reserve of disk space held from open() is given
// back at that moment, so the closing status still fits on a full disk.

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "mtp/base/Result.h"
#include "mtp/io/RunRecords.h"

namespace mtp {

/// Options of a RunFileWriter.
struct RunFileWriterOptions {
  /// Time between commits in seconds (clamped to [0.001, 0.1]).
  double commit_interval_s = 0.05;
  /// Replace an existing file at the path (otherwise open() fails on an existing file).
  bool overwrite = false;
  /// How long finish() keeps trying to fold the WAL back into the file while readers hold it (s);
  /// after that the run is closed without the final checkpoint (selfContained() false).
  double close_timeout_s = 2.0;
};

/// Records one run into a new .mtprun file (schema RunFileWriter::kSchemaVersion).
class RunFileWriter {
 public:
  /// Schema version written into the file (PRAGMA user_version); readers refuse newer ones.
  static constexpr int kSchemaVersion = 3;  ///< 2: ticks carry the predictor error ē; 3: frames their σ, cov
  /// SQLite application_id of .mtprun files ('MTPR').
  static constexpr int kApplicationId = 0x4D545052;

  /// Creates `path`, writes the provenance with status running and starts the writer thread.
  /// Errors (message names the path and the cause): IoErrc::RunFileExists (a file is there and
  /// !overwrite), IoErrc::RunFileRefused (a directory, a dangling symbolic link, not a regular file),
  /// IoErrc::RunFileBusy (another live run writes it: never touched, even with overwrite),
  /// IoErrc::RunFileOpen.
  static Result<std::unique_ptr<RunFileWriter>> open(const std::filesystem::path& path, RunProvenance provenance,
                                                     RunFileWriterOptions options = {});
  ~RunFileWriter();  ///< Without finish(): flushes and leaves the run marked interrupted.
  RunFileWriter(const RunFileWriter&) = delete;
  RunFileWriter& operator=(const RunFileWriter&) = delete;

  /// Queue records (any thread). They never wait on the disk while fewer than kMaxPendingRecords
  /// ticks or frames are queued (over a minute of a 1 kHz run); beyond that an append waits until
  /// the writer thread has taken the queue, so a producer faster than the disk (a simulation on
  /// the virtual clock) cannot grow the memory without bound.
  static constexpr std::size_t kMaxPendingRecords = 65536;
  void appendTick(const TickRecord& tick);
  void appendTicks(const std::vector<TickRecord>& ticks);
  void appendFrame(const FrameRecord& frame);
  void appendFrames(const std::vector<FrameRecord>& frames);
  void appendTarget(const TargetRecord& target);
  void appendEvent(const EventRecord& event);
  void appendEvent(double t_s, std::string kind, std::string text);

  /// Parameters known only at the end of the run (e.g. a calibration's result): they replace the
  /// provenance's parameters when finish() is called (not before, so an interrupted run keeps the
  /// ones it was opened with). Owner thread.
  void setFinalParameters(nlohmann::json parameters);

  /// Blocks until every record queued so far is committed. Returns the first write error.
  Status flush();
  /// True once a commit failed (any thread, lock-free): recording has stopped; end the run.
  bool failed() const;
  /// The first write error (Ok while none).
  Status error() const;
  /// Flushes, writes the stop time and `status` (Success, Aborted or Failed) with `reason`,
  /// checkpoints the WAL and closes the file (a finished file is one self-contained file).
  /// Further appends are ignored. Calling it twice returns the first result. After a write error
  /// the status is Failed and the reason carries the error, and the error is returned. Readers that
  /// hold the file do not make it fail: it retries for close_timeout_s, then closes without the final
  /// checkpoint (the data stays in "RUN-wal"; selfContained() false).
  Status finish(RunStatus status, const std::string& reason = "");
  /// After finish(): the .mtprun alone holds the whole run (WAL folded in).
  bool selfContained() const;

  /// True while a writer (in any process on this machine) holds the run file at `path`.
  static bool isLive(const std::filesystem::path& path);

  /// The provenance as written (uuid, host and start time filled in).
  const RunProvenance& provenance() const;
  const std::filesystem::path& path() const;

 private:
  struct Impl;
  explicit RunFileWriter(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace mtp
