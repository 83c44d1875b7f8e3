#pragma once
// Reads a run file for review (File → Open run) off the GUI thread: load() starts a worker thread
// that opens the file with io/RunFileReader (read-only), streams its ticks (forEachTick: the memory
// kept is the decimated samples, whatever the run's length) into a RecordedRun and
// hands it back on the GUI thread (loaded) or says why it could not (failed: the reader's message,
// naming the file). One load at a time: load() while one runs fails at once (the GUI never waits).
// The destructor waits for a running read (bounded by the file's size).

#include <QObject>
#include <QString>
#include <atomic>
#include <memory>
#include <thread>

#include "mtp/base/Result.h"
#include "mtp/widgets/RecordedRun.h"

namespace mtp {

/// Background reader of .mtprun files for the plots.
class RunFileLoader : public QObject {
  Q_OBJECT
 public:
  explicit RunFileLoader(QObject* parent = nullptr);
  ~RunFileLoader() override;

  /// The whole read, on the calling thread (the worker's job; tests). Errors: the reader's
  /// (IoErrc::RunFileMissing, IoErrc::RunFileNotSqlite, …), WorkbenchErrc::RunFileEmpty for a file without ticks.
  static Result<RecordedRun> read(const QString& file);
  /// Starts reading `file` on a worker thread; loaded / failed follow on the GUI thread.
  void load(const QString& file);
  bool busy() const { return worker_.joinable() && !*done_; }

 signals:
  void loaded(const mtp::RecordedRun& run);
  void failed(const QString& file, const QString& reason);

 private:
  std::thread worker_;
  std::shared_ptr<std::atomic<bool>> done_;
  unsigned generation_ = 0;  ///< answers of an older load() are dropped
};

}  // namespace mtp
