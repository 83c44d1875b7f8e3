// RunFileWriter: batches records in memory, a writer thread commits them every ≤ 100 ms.
#include "mtp/io/RunFileWriter.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <mutex>
#include <optional>
#include <random>
#include <thread>

#include "mtp/io/IoErrc.h"
#include "mtp/io/OutputPath.h"
#include "mtp/io/RunFileSchema.h"

namespace mtp {
namespace {

namespace fs = std::filesystem;

using runfile::bindReal;
using runfile::Statement;

std::string utcNow() {
  const auto now = std::chrono::system_clock::now();
  const std::time_t secs = std::chrono::system_clock::to_time_t(now);
  const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count() % 1000;
  std::tm tm{};
  gmtime_r(&secs, &tm);
  std::array<char, 96> buf{};
  std::snprintf(buf.data(), buf.size(), "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", tm.tm_year + 1900, tm.tm_mon + 1,
                tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec, static_cast<int>(ms));
  return buf.data();
}

std::string newUuid() {
  std::random_device rd;
  std::mt19937_64 gen((static_cast<std::uint64_t>(rd()) << 32) ^ rd() ^
                      static_cast<std::uint64_t>(std::chrono::steady_clock::now().time_since_epoch().count()));
  std::array<unsigned char, 16> b{};
  for (auto& c : b) c = static_cast<unsigned char>(gen() & 0xFF);
  b[6] = static_cast<unsigned char>((b[6] & 0x0F) | 0x40);  // version 4
  b[8] = static_cast<unsigned char>((b[8] & 0x3F) | 0x80);  // RFC 4122 variant
  std::string s;
  static constexpr char kHex[] = "0123456789abcdef";
  for (std::size_t i = 0; i < b.size(); ++i) {
    if (i == 4 || i == 6 || i == 8 || i == 10) s += '-';
    s += kHex[b[i] >> 4];
    s += kHex[b[i] & 0x0F];
  }
  return s;
}

std::string hostName() {
  std::array<char, 256> buf{};
  if (gethostname(buf.data(), buf.size() - 1) != 0) return "unknown";
  return buf.data();
}

fs::path sidecar(const fs::path& p, const char* suffix) { return p.string() + suffix; }

/// Disk space held from open() and given back after a write error, so that the closing status
/// still fits on a full disk (a few WAL frames).
constexpr off_t kReserveBytes = 256 * 1024;

/// True when a live writer holds `file` (exclusive flock). The probe's own shared lock, if taken,
/// goes with its descriptor at once; `file` is never one SQLite holds POSIX locks on (the WAL),
/// so closing the descriptor does not disturb any connection of this process.
bool lockHeld(const fs::path& file) {
  const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW);
  if (fd < 0) return false;
  const bool held = ::flock(fd, LOCK_SH | LOCK_NB) != 0 && errno == EWOULDBLOCK;
  ::close(fd);
  return held;
}

/// Opens (creating) and exclusively locks `wal`. A file nobody holds is taken over (stale, from a
/// crashed or a finished run). Returns the descriptor, or −1 with `busy` (a live writer holds it)
/// or `err` set.
int acquireLock(const fs::path& wal, bool& busy, std::string& err) {
  busy = false;
  for (int attempt = 0; attempt < 50; ++attempt) {
    const int fd = ::open(wal.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0644);
    if (fd < 0) {
      err = std::strerror(errno);
      return -1;
    }
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      const int e = errno;
      ::close(fd);
      if (e != EWOULDBLOCK) {
        err = std::strerror(e);
        return -1;
      }
      // A live writer, or a reader probing for a moment: look again shortly.
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
      busy = true;
      continue;
    }
    // Locked: make sure it is still the file at that name (not unlinked and replaced meanwhile).
    struct stat a {};
    struct stat b {};
    if (::fstat(fd, &a) == 0 && ::stat(wal.c_str(), &b) == 0 && a.st_ino == b.st_ino && a.st_dev == b.st_dev) {
      busy = false;
      return fd;
    }
    ::close(fd);
  }
  if (!busy) err = "cannot lock '" + wal.string() + "'";
  return -1;
}

/// An unnamed file of kReserveBytes in `dir` (on the run file's file system); −1 when there is not
/// that much space (errno ENOSPC) or the file system cannot hold one.
int makeReserve(const fs::path& dir, int& err) {
  int fd = ::open(dir.c_str(), O_TMPFILE | O_RDWR | O_CLOEXEC, 0600);
  if (fd < 0) {
    std::string tmpl = (dir / ".mtprun-reserve-XXXXXX").string();
    fd = ::mkostemp(tmpl.data(), O_CLOEXEC);
    if (fd >= 0) ::unlink(tmpl.c_str());
  }
  if (fd < 0) {
    err = errno;
    return -1;
  }
  err = ::posix_fallocate(fd, 0, kReserveBytes);
  if (err != 0) {
    ::close(fd);
    return -1;
  }
  return fd;
}

/// Records taken from producers in one go.
struct Batch {
  std::vector<TickRecord> ticks;
  std::vector<FrameRecord> frames;
  std::vector<TargetRecord> targets;
  std::vector<EventRecord> events;
  bool empty() const { return ticks.empty() && frames.empty() && targets.empty() && events.empty(); }
  void clear() {
    ticks.clear();
    frames.clear();
    targets.clear();
    events.clear();
  }
};

const std::string kInsertTick = std::string("INSERT INTO ticks(") + runfile::kTickColumns +
                                ") VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?)";
const std::string kInsertFrame = std::string("INSERT INTO frames(") + runfile::kFrameColumns +
                                 ") VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?)";
constexpr const char* kInsertTarget =
    "INSERT INTO targets(t_s, stripe_index, row_index, x_um, y_um, theta_rad, fine_x_um, fine_y_um,"
    " offset_code) VALUES (?,?,?,?,?,?,?,?,?)";
constexpr const char* kInsertEvent = "INSERT INTO events(t_s, kind, text) VALUES (?,?,?)";

}  // namespace

struct RunFileWriter::Impl {
  std::filesystem::path path;
  RunProvenance provenance;
  std::chrono::microseconds interval{50000};
  sqlite3* db = nullptr;
  Statement insTick, insFrame, insTarget, insEvent;

  std::mutex m;
  std::condition_variable wake;      // writer thread: records pending / flush / stop
  std::condition_variable written;   // flush(): a batch was committed
  Batch pending;                     // guarded by m
  std::uint64_t flushRequested = 0;  // guarded by m
  std::uint64_t flushDone = 0;       // guarded by m
  bool stopping = false;             // guarded by m
  bool closed = false;               // guarded by m (after finish: appends ignored)
  Status firstError = Ok{};          // guarded by m
  std::atomic<bool> failedFlag{false};
  std::optional<Status> finishResult;
  std::chrono::milliseconds closeTimeout{2000};
  bool selfContained = false;                     // owner thread, after finish()
  int lockFd = -1;                                // exclusive flock on "RUN-wal" while the run is live
  int reserveFd = -1;                             // kReserveBytes of disk space, released on a write error
  std::optional<nlohmann::json> finalParameters;  // owner thread
  std::thread thread;

  ~Impl() {
    if (db) sqlite3_close(db);
    releaseReserve();
    if (lockFd >= 0) ::close(lockFd);  // after sqlite3_close: the lock covers the whole live run
  }

  void releaseReserve() {
    if (reserveFd >= 0) ::close(reserveFd);
    reserveFd = -1;
  }

  std::string dbError(const std::string& what) const {
    return what + " in run file '" + path.string() + "': " + (db ? sqlite3_errmsg(db) : "no database");
  }

  bool exec(const char* sql, std::string& err) {
    char* msg = nullptr;
    if (sqlite3_exec(db, sql, nullptr, nullptr, &msg) != SQLITE_OK) {
      err = msg ? msg : sqlite3_errmsg(db);
      sqlite3_free(msg);
      return false;
    }
    return true;
  }

  /// Inserts a batch in one transaction and commits (writer thread, or the owner after join).
  Status write(const Batch& b) {
    if (b.empty()) return Ok{};
    std::string err;
    if (!exec("BEGIN", err)) return Status::fail(IoErrc::RunFileWrite, writeError("begin: " + err));
    std::string stepError;  // the first failed insert's message, taken before the reset clears it
    auto step = [&](sqlite3_stmt* s) {
      const int rc = sqlite3_step(s);
      if (rc != SQLITE_DONE && stepError.empty()) stepError = sqlite3_errmsg(db);
      sqlite3_reset(s);
      sqlite3_clear_bindings(s);
      return rc == SQLITE_DONE;
    };
    bool ok = true;
    for (const auto& t : b.ticks) {
      sqlite3_stmt* s = insTick.get();
      bindReal(s, 1, t.t_s);
      for (int a = 0; a < 2; ++a) {
        const AxisTick& x = t.axis(a);
        int o = 2 + a * runfile::kTickAxisColumns;
        for (double v : {x.desired_um, x.reference_um, x.model_um, x.measured_um, x.correction_um, x.feedback_um,
                         x.voltage_v, x.encoder_um, x.true_um}) {
          bindReal(s, o++, v);
        }
      }
      bindReal(s, 20, t.theta_measured_rad);
      bindReal(s, 21, t.theta_true_rad);
      bindReal(s, 22, t.quality);
      bindReal(s, 23, t.x.predictor_error_um);
      bindReal(s, 24, t.y.predictor_error_um);
      ok = ok && step(s);
    }
    for (const auto& f : b.frames) {
      sqlite3_stmt* s = insFrame.get();
      bindReal(s, 1, f.t_s);
      bindReal(s, 2, f.ready_t_s);
      sqlite3_bind_int(s, 3, f.ok ? 1 : 0);
      bindReal(s, 4, f.x_px);
      bindReal(s, 5, f.y_px);
      bindReal(s, 6, f.theta_rad);
      bindReal(s, 7, f.x_um);
      bindReal(s, 8, f.y_um);
      bindReal(s, 9, f.quality);
      bindReal(s, 10, f.residual_px);
      sqlite3_bind_int(s, 11, f.iterations);
      sqlite3_bind_text(s, 12, f.error.c_str(), static_cast<int>(f.error.size()), SQLITE_TRANSIENT);
      bindReal(s, 13, f.sigma_x_um);
      bindReal(s, 14, f.sigma_y_um);
      bindReal(s, 15, f.sigma_theta_rad);
      for (int k = 0; k < 6; ++k) bindReal(s, 16 + k, f.cov_px[k]);
      ok = ok && step(s);
    }
    for (const auto& t : b.targets) {
      sqlite3_stmt* s = insTarget.get();
      bindReal(s, 1, t.t_s);
      sqlite3_bind_int(s, 2, t.stripe_index);
      sqlite3_bind_int(s, 3, t.row_index);
      bindReal(s, 4, t.x_um);
      bindReal(s, 5, t.y_um);
      bindReal(s, 6, t.theta_rad);
      bindReal(s, 7, t.fine_x_um);
      bindReal(s, 8, t.fine_y_um);
      sqlite3_bind_int64(s, 9, t.offset_code);
      ok = ok && step(s);
    }
    for (const auto& e : b.events) {
      sqlite3_stmt* s = insEvent.get();
      bindReal(s, 1, e.t_s);
      sqlite3_bind_text(s, 2, e.kind.c_str(), static_cast<int>(e.kind.size()), SQLITE_TRANSIENT);
      sqlite3_bind_text(s, 3, e.text.c_str(), static_cast<int>(e.text.size()), SQLITE_TRANSIENT);
      ok = ok && step(s);
    }
    if (!ok) {
      rollback();
      return Status::fail(IoErrc::RunFileWrite, writeError("insert: " + stepError));
    }
    if (!exec("COMMIT", err)) {
      rollback();
      return Status::fail(IoErrc::RunFileWrite, writeError("commit: " + err));
    }
    return Ok{};
  }

  std::string writeError(const std::string& what) const {
    return "cannot write run file '" + path.string() + "' (" + what + ")";
  }

  void rollback() {
    std::string ignored;
    if (!sqlite3_get_autocommit(db)) exec("ROLLBACK", ignored);
  }

  /// Writer thread: every interval (or on flush/stop) takes the pending batch and commits it.
  void run() {
    Batch local;
    std::unique_lock lock(m);
    for (;;) {
      wake.wait_for(lock, interval, [&] {
        return stopping || flushRequested > flushDone || pending.ticks.size() >= kMaxPendingRecords ||
               pending.frames.size() >= kMaxPendingRecords;
      });
      std::swap(local, pending);
      const std::uint64_t target = flushRequested;
      const bool stop = stopping;
      lock.unlock();
      Status st = failedFlag.load() ? Status(Ok{}) : write(local);
      local.clear();
      lock.lock();
      if (!st.ok() && firstError.ok()) {
        // Recording ends here: nothing after a lost batch could be trusted to be complete.
        firstError = st;
        failedFlag.store(true);
        closed = true;
        pending.clear();
      }
      flushDone = target;
      written.notify_all();
      if (stop && pending.empty()) return;
    }
  }

  /// Appender (holding `m`): while the queue holds kMaxPendingRecords ticks or frames, wakes the
  /// writer thread and waits until it has taken them (or the recording is closed).
  void waitForRoom(std::unique_lock<std::mutex>& lock) {
    const auto full = [&] {
      return pending.ticks.size() >= kMaxPendingRecords || pending.frames.size() >= kMaxPendingRecords;
    };
    while (!closed && !stopping && full()) {
      wake.notify_all();
      written.wait(lock);
    }
  }

  void stopThread() {
    {
      std::lock_guard lock(m);
      stopping = true;
    }
    wake.notify_all();
    if (thread.joinable()) thread.join();
  }

  Status setStatus(RunStatus status, const std::string& reason, bool stop) {
    Statement up(db, stop ? "UPDATE run SET status = ?, reason = ?, stop_utc = ? WHERE id = 1"
                          : "UPDATE run SET status = ?, reason = ? WHERE id = 1");
    if (!up.ok()) return Status::fail(IoErrc::RunFileWrite, dbError("update status"));
    const std::string name = toString(status);
    const std::string now = utcNow();
    sqlite3_bind_text(up.get(), 1, name.c_str(), -1, SQLITE_TRANSIENT);
    sqlite3_bind_text(up.get(), 2, reason.c_str(), -1, SQLITE_TRANSIENT);
    if (stop) sqlite3_bind_text(up.get(), 3, now.c_str(), -1, SQLITE_TRANSIENT);
    if (sqlite3_step(up.get()) != SQLITE_DONE) return Status::fail(IoErrc::RunFileWrite, dbError("update status"));
    return Ok{};
  }

  /// Folds the WAL back into the file and leaves WAL mode. Readers may hold it: retried until
  /// `closeTimeout`, then as much as they allow is copied (passive checkpoint). True when the file
  /// alone holds every commit.
  bool foldWal() {
    const auto deadline = std::chrono::steady_clock::now() + closeTimeout;
    sqlite3_busy_timeout(db, 50);
    bool folded = false;
    for (;;) {
      int log = -1, copied = -1;
      const int rc = sqlite3_wal_checkpoint_v2(db, nullptr, SQLITE_CHECKPOINT_TRUNCATE, &log, &copied);
      if (rc == SQLITE_OK) {
        folded = true;
        // Needs an exclusive lock: only when no reader has the file open.
        Statement mode(db, "PRAGMA journal_mode = DELETE");
        if (mode.ok() && sqlite3_step(mode.get()) == SQLITE_ROW && runfile::columnText(mode.get(), 0) == "delete")
          return true;
      } else if (rc != SQLITE_BUSY && rc != SQLITE_LOCKED) {
        return false;  // I/O error, disk full: the WAL keeps what the file lacks
      }
      if (std::chrono::steady_clock::now() >= deadline) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    if (!folded) {
      int log = -1, copied = -1;
      if (sqlite3_wal_checkpoint_v2(db, nullptr, SQLITE_CHECKPOINT_PASSIVE, &log, &copied) == SQLITE_OK)
        folded = log >= 0 && log == copied;
    }
    return folded;
  }
};

RunFileWriter::RunFileWriter(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

Result<std::unique_ptr<RunFileWriter>> RunFileWriter::open(const std::filesystem::path& path, RunProvenance provenance,
                                                           RunFileWriterOptions options) {
  using R = Result<std::unique_ptr<RunFileWriter>>;
  const std::string name = "'" + path.string() + "'";
  if (Status st = checkOutputPath(path, options.overwrite); !st.ok()) {
    if (st.error().code == IoErrc::OutputExists)
      return R::fail(IoErrc::RunFileExists, "run file " + name + " already exists (not overwritten; add --overwrite)");
    return R::fail(IoErrc::RunFileRefused, "run file " + st.error().message);
  }
  auto impl = std::make_unique<Impl>();
  impl->path = path;
  const double interval = std::clamp(options.commit_interval_s, 0.001, 0.1);
  impl->interval = std::chrono::microseconds(static_cast<std::int64_t>(interval * 1e6));
  impl->closeTimeout =
      std::chrono::milliseconds(static_cast<std::int64_t>(std::clamp(options.close_timeout_s, 0.0, 60.0) * 1e3));
  if (provenance.uuid.empty()) provenance.uuid = newUuid();
  if (provenance.host.empty()) provenance.host = hostName();
  if (provenance.start_utc.empty()) provenance.start_utc = utcNow();
  impl->provenance = std::move(provenance);
  const RunProvenance& p = impl->provenance;

  // 1. The live-run lock, on the WAL's name, before the file appears under its own.
  const fs::path wal = sidecar(path, "-wal");
  bool busy = false;
  std::string err;
  impl->lockFd = acquireLock(wal, busy, err);
  if (impl->lockFd < 0) {
    if (busy) return R::fail(IoErrc::RunFileBusy, "run file " + name + " is being written by a live run (not touched)");
    return R::fail(IoErrc::RunFileOpen, "cannot create run file " + name + ": " + err);
  }
  // Ours now: a WAL or shared-memory index left there belongs to an old file at this name.
  (void)::ftruncate(impl->lockFd, 0);
  std::error_code ec;
  fs::remove(sidecar(path, "-shm"), ec);
  fs::remove(sidecar(path, "-journal"), ec);
  fs::path dir = path.parent_path();
  if (dir.empty()) dir = ".";
  const fs::path temp = temporarySibling(path);
  // Until published, a failure leaves nothing behind (the lock file goes when no run file is there).
  auto abandon = [&](R error) {
    if (impl->db) sqlite3_close(impl->db);
    impl->db = nullptr;
    fs::remove(temp, ec);
    for (const char* suffix : {"-wal", "-shm", "-journal"}) fs::remove(sidecar(temp, suffix), ec);
    if (!fs::exists(fs::symlink_status(path, ec))) fs::remove(wal, ec);
    return error;
  };

  // 2. Space for the closing status, whatever happens to the disk during the run.
  int reserveErr = 0;
  impl->reserveFd = makeReserve(dir, reserveErr);
  if (impl->reserveFd < 0 && reserveErr == ENOSPC)
    return abandon(R::fail(IoErrc::RunFileOpen, "cannot create run file " + name + ": no space left on the device"));

  // 3. The complete empty run (schema, provenance, status running) under a temporary name.
  if (sqlite3_open_v2(temp.c_str(), &impl->db, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_NOMUTEX,
                      nullptr) != SQLITE_OK) {
    return abandon(R::fail(IoErrc::RunFileOpen, impl->dbError("cannot create")));
  }
  sqlite3_busy_timeout(impl->db, 2000);
  const std::string pragmas = "PRAGMA application_id = " + std::to_string(kApplicationId) +
                              "; PRAGMA user_version = " + std::to_string(kSchemaVersion) +
                              "; PRAGMA journal_mode = WAL;";
  if (!impl->exec(pragmas.c_str(), err) || !impl->exec("BEGIN", err) || !impl->exec(runfile::kSchemaSql, err)) {
    return abandon(R::fail(IoErrc::RunFileOpen, "cannot create run file " + name + ": " + err));
  }
  {
    Statement ins(impl->db,
                  "INSERT INTO run(id, uuid, kind, protocol, path_name, program_version, git_hash, host, pid,"
                  " simulated, start_utc, stop_utc, status, reason, profile, calibration_ids, parameters)"
                  " VALUES (1,?,?,?,?,?,?,?,?,?,?,NULL,'running','',?,?,?)");
    if (!ins.ok()) return abandon(R::fail(IoErrc::RunFileOpen, impl->dbError("cannot create")));
    const std::string profile = p.profile.dump();
    const std::string calib = nlohmann::json(p.calibration_ids).dump();
    const std::string params = p.parameters.dump();
    sqlite3_stmt* s = ins.get();
    int i = 1;
    for (const std::string* v :
         {&p.uuid, &p.kind, &p.protocol, &p.path_name, &p.program_version, &p.git_hash, &p.host}) {
      sqlite3_bind_text(s, i++, v->c_str(), static_cast<int>(v->size()), SQLITE_TRANSIENT);
    }
    sqlite3_bind_int64(s, i++, static_cast<std::int64_t>(getpid()));
    sqlite3_bind_int(s, i++, p.simulated ? 1 : 0);
    for (const std::string* v : {&p.start_utc, &profile, &calib, &params}) {
      sqlite3_bind_text(s, i++, v->c_str(), static_cast<int>(v->size()), SQLITE_TRANSIENT);
    }
    if (sqlite3_step(s) != SQLITE_DONE)
      return abandon(R::fail(IoErrc::RunFileOpen, impl->dbError("cannot write provenance")));
  }
  if (!impl->exec("COMMIT", err))
    return abandon(R::fail(IoErrc::RunFileOpen, "cannot create run file " + name + ": " + err));
  // Closing folds the temporary's WAL in; the file stays in WAL mode (its header says so).
  if (sqlite3_close(impl->db) != SQLITE_OK)
    return abandon(R::fail(IoErrc::RunFileOpen, impl->dbError("cannot create")));
  impl->db = nullptr;

  // 4. Publish: the path holds the complete file or nothing (never replaces unless overwrite).
  if (Status st = publishFile(temp, path, options.overwrite); !st.ok()) {
    if (st.error().code == IoErrc::OutputExists)
      return abandon(R::fail(IoErrc::RunFileExists, "run file " + name + " already exists (not overwritten)"));
    return abandon(R::fail(IoErrc::RunFileOpen, st.error().message));
  }

  // 5. The live connection, on the published file and the locked WAL.
  if (sqlite3_open_v2(path.c_str(), &impl->db, SQLITE_OPEN_READWRITE | SQLITE_OPEN_NOMUTEX, nullptr) != SQLITE_OK)
    return R::fail(IoErrc::RunFileOpen, impl->dbError("cannot open"));
  sqlite3_busy_timeout(impl->db, 2000);
  if (!impl->exec("PRAGMA synchronous = NORMAL;", err))
    return R::fail(IoErrc::RunFileOpen, "cannot open run file " + name + ": " + err);
  impl->insTick = Statement(impl->db, kInsertTick.c_str());
  impl->insFrame = Statement(impl->db, kInsertFrame.c_str());
  impl->insTarget = Statement(impl->db, kInsertTarget);
  impl->insEvent = Statement(impl->db, kInsertEvent);
  if (!impl->insTick.ok() || !impl->insFrame.ok() || !impl->insTarget.ok() || !impl->insEvent.ok()) {
    return R::fail(IoErrc::RunFileOpen, impl->dbError("cannot prepare inserts"));
  }
  impl->pending.ticks.reserve(2048);
  Impl* raw = impl.get();
  impl->thread = std::thread([raw] { raw->run(); });
  return std::unique_ptr<RunFileWriter>(new RunFileWriter(std::move(impl)));
}

bool RunFileWriter::isLive(const std::filesystem::path& path) { return lockHeld(sidecar(path, "-wal")); }

RunFileWriter::~RunFileWriter() {
  if (!impl_ || impl_->finishResult) return;
  impl_->stopThread();
  // Not finished by the owner: the run did not end cleanly.
  if (impl_->db) (void)impl_->setStatus(RunStatus::Interrupted, "writer destroyed without finish()", true);
}

void RunFileWriter::appendTick(const TickRecord& tick) {
  std::unique_lock lock(impl_->m);
  impl_->waitForRoom(lock);
  if (!impl_->closed) impl_->pending.ticks.push_back(tick);
}
void RunFileWriter::appendTicks(const std::vector<TickRecord>& ticks) {
  std::unique_lock lock(impl_->m);
  impl_->waitForRoom(lock);
  if (!impl_->closed) impl_->pending.ticks.insert(impl_->pending.ticks.end(), ticks.begin(), ticks.end());
}
void RunFileWriter::appendFrame(const FrameRecord& frame) {
  std::unique_lock lock(impl_->m);
  impl_->waitForRoom(lock);
  if (!impl_->closed) impl_->pending.frames.push_back(frame);
}
void RunFileWriter::appendFrames(const std::vector<FrameRecord>& frames) {
  std::unique_lock lock(impl_->m);
  impl_->waitForRoom(lock);
  if (!impl_->closed) impl_->pending.frames.insert(impl_->pending.frames.end(), frames.begin(), frames.end());
}
void RunFileWriter::appendTarget(const TargetRecord& target) {
  std::lock_guard lock(impl_->m);
  if (!impl_->closed) impl_->pending.targets.push_back(target);
}
void RunFileWriter::appendEvent(const EventRecord& event) {
  std::lock_guard lock(impl_->m);
  if (!impl_->closed) impl_->pending.events.push_back(event);
}
void RunFileWriter::appendEvent(double t_s, std::string kind, std::string text) {
  appendEvent(EventRecord{t_s, std::move(kind), std::move(text)});
}

void RunFileWriter::setFinalParameters(nlohmann::json parameters) {
  if (!impl_->finishResult) impl_->finalParameters = std::move(parameters);
}

Status RunFileWriter::flush() {
  std::unique_lock lock(impl_->m);
  if (impl_->finishResult) return *impl_->finishResult;
  const std::uint64_t ticket = ++impl_->flushRequested;
  impl_->wake.notify_all();
  impl_->written.wait(lock, [&] { return impl_->flushDone >= ticket; });
  return impl_->firstError;
}

bool RunFileWriter::failed() const { return impl_->failedFlag.load(); }

Status RunFileWriter::error() const {
  std::lock_guard lock(impl_->m);
  return impl_->firstError;
}

bool RunFileWriter::selfContained() const { return impl_->selfContained; }

Status RunFileWriter::finish(RunStatus status, const std::string& reason) {
  if (impl_->finishResult) return *impl_->finishResult;
  {
    std::lock_guard lock(impl_->m);
    impl_->closed = true;
  }
  impl_->stopThread();  // drains everything queued before `closed`
  Status result = impl_->firstError;
  std::string why = reason;
  if (status == RunStatus::Running || status == RunStatus::Interrupted) status = RunStatus::Failed;
  if (!result.ok()) {
    // A lost batch: the record is incomplete, whatever the run itself did.
    status = RunStatus::Failed;
    why = (why.empty() ? "" : why + "; ") + result.error().message;
    impl_->releaseReserve();  // room for the closing status on a full disk
  }
  if (impl_->finalParameters && result.ok()) {
    Statement up(impl_->db, "UPDATE run SET parameters = ? WHERE id = 1");
    const std::string params = impl_->finalParameters->dump();
    if (!up.ok() || sqlite3_bind_text(up.get(), 1, params.c_str(), -1, SQLITE_TRANSIENT) != SQLITE_OK ||
        sqlite3_step(up.get()) != SQLITE_DONE) {
      result = Status::fail(IoErrc::RunFileWrite, impl_->dbError("update parameters"));
    } else {
      impl_->provenance.parameters = *impl_->finalParameters;
    }
  }
  Status st = impl_->setStatus(status, why, true);
  if (result.ok() && !st.ok()) result = st;
  impl_->insTick = {};
  impl_->insFrame = {};
  impl_->insTarget = {};
  impl_->insEvent = {};
  // A finished run is one self-contained file: fold the WAL back in, leave WAL mode (readers allowing).
  impl_->selfContained = st.ok() && impl_->foldWal();
  if (sqlite3_close(impl_->db) != SQLITE_OK && result.ok()) {
    result = Status::fail(IoErrc::RunFileWrite, impl_->dbError("cannot close"));
  }
  impl_->db = nullptr;
  impl_->releaseReserve();
  ::close(impl_->lockFd);  // the run is over: no longer live
  impl_->lockFd = -1;
  impl_->finishResult = result;
  return result;
}

const RunProvenance& RunFileWriter::provenance() const { return impl_->provenance; }
const std::filesystem::path& RunFileWriter::path() const { return impl_->path; }

}  // namespace mtp
