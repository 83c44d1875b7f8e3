// RunFileWriter: batches records in memory, a writer thread commits them every ≤ 100 ms.
#include "mtp/io/RunFileWriter.h"

#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <ctime>
#include <mutex>
#include <optional>
#include <random>
#include <thread>

#include "mtp/io/RunFileSchema.h"

namespace mtp {
namespace {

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
                                ") VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?)";
constexpr const char* kInsertFrame =
    "INSERT INTO frames(t_s, ready_t_s, ok, x_px, y_px, theta_rad, x_um, y_um, quality, residual_px,"
    " iterations, error) VALUES (?,?,?,?,?,?,?,?,?,?,?,?)";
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
  std::optional<Status> finishResult;
  std::optional<nlohmann::json> finalParameters;  // owner thread
  std::thread thread;

  ~Impl() {
    if (db) sqlite3_close(db);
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
    if (!exec("BEGIN", err)) return Status::fail("run_file_write", dbError("begin: " + err));
    auto step = [&](sqlite3_stmt* s) {
      const int rc = sqlite3_step(s);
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
      const std::string msg = dbError("insert");
      exec("ROLLBACK", err);
      return Status::fail("run_file_write", msg);
    }
    if (!exec("COMMIT", err)) return Status::fail("run_file_write", dbError("commit: " + err));
    return Ok{};
  }

  /// Writer thread: every interval (or on flush/stop) takes the pending batch and commits it.
  void run() {
    Batch local;
    std::unique_lock lock(m);
    for (;;) {
      wake.wait_for(lock, interval, [&] { return stopping || flushRequested > flushDone; });
      std::swap(local, pending);
      const std::uint64_t target = flushRequested;
      const bool stop = stopping;
      lock.unlock();
      Status st = write(local);
      local.clear();
      lock.lock();
      if (!st.ok() && firstError.ok()) firstError = st;
      flushDone = target;
      written.notify_all();
      if (stop && pending.empty()) return;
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
    if (!up.ok()) return Status::fail("run_file_write", dbError("update status"));
    const std::string name = toString(status);
    const std::string now = utcNow();
    sqlite3_bind_text(up.get(), 1, name.c_str(), -1, SQLITE_TRANSIENT);
    sqlite3_bind_text(up.get(), 2, reason.c_str(), -1, SQLITE_TRANSIENT);
    if (stop) sqlite3_bind_text(up.get(), 3, now.c_str(), -1, SQLITE_TRANSIENT);
    if (sqlite3_step(up.get()) != SQLITE_DONE) return Status::fail("run_file_write", dbError("update status"));
    return Ok{};
  }
};

RunFileWriter::RunFileWriter(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

Result<std::unique_ptr<RunFileWriter>> RunFileWriter::open(const std::filesystem::path& path, RunProvenance provenance,
                                                           RunFileWriterOptions options) {
  using R = Result<std::unique_ptr<RunFileWriter>>;
  std::error_code ec;
  if (std::filesystem::exists(path, ec)) {
    if (!options.overwrite)
      return R::fail("run_file_exists", "run file '" + path.string() + "' already exists (not overwritten)");
    for (const char* suffix : {"", "-wal", "-shm", "-journal"}) {
      std::filesystem::remove(path.string() + suffix, ec);
    }
  }
  auto impl = std::make_unique<Impl>();
  impl->path = path;
  const double interval = std::clamp(options.commit_interval_s, 0.001, 0.1);
  impl->interval = std::chrono::microseconds(static_cast<std::int64_t>(interval * 1e6));
  if (provenance.uuid.empty()) provenance.uuid = newUuid();
  if (provenance.host.empty()) provenance.host = hostName();
  if (provenance.start_utc.empty()) provenance.start_utc = utcNow();
  impl->provenance = std::move(provenance);
  const RunProvenance& p = impl->provenance;

  if (sqlite3_open_v2(path.c_str(), &impl->db, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_NOMUTEX,
                      nullptr) != SQLITE_OK) {
    return R::fail("run_file_open", impl->dbError("cannot create"));
  }
  sqlite3_busy_timeout(impl->db, 2000);
  std::string err;
  const std::string pragmas = "PRAGMA application_id = " + std::to_string(kApplicationId) +
                              "; PRAGMA user_version = " + std::to_string(kSchemaVersion) +
                              "; PRAGMA journal_mode = WAL; PRAGMA synchronous = NORMAL;";
  if (!impl->exec(pragmas.c_str(), err) || !impl->exec("BEGIN", err) || !impl->exec(runfile::kSchemaSql, err)) {
    return R::fail("run_file_open", "cannot create run file '" + path.string() + "': " + err);
  }
  {
    Statement ins(impl->db,
                  "INSERT INTO run(id, uuid, kind, protocol, path_name, program_version, git_hash, host, pid,"
                  " simulated, start_utc, stop_utc, status, reason, profile, calibration_ids, parameters)"
                  " VALUES (1,?,?,?,?,?,?,?,?,?,?,NULL,'running','',?,?,?)");
    if (!ins.ok()) return R::fail("run_file_open", impl->dbError("cannot create"));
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
    if (sqlite3_step(s) != SQLITE_DONE) return R::fail("run_file_open", impl->dbError("cannot write provenance"));
  }
  if (!impl->exec("COMMIT", err))
    return R::fail("run_file_open", "cannot create run file '" + path.string() + "': " + err);
  impl->insTick = Statement(impl->db, kInsertTick.c_str());
  impl->insFrame = Statement(impl->db, kInsertFrame);
  impl->insTarget = Statement(impl->db, kInsertTarget);
  impl->insEvent = Statement(impl->db, kInsertEvent);
  if (!impl->insTick.ok() || !impl->insFrame.ok() || !impl->insTarget.ok() || !impl->insEvent.ok()) {
    return R::fail("run_file_open", impl->dbError("cannot prepare inserts"));
  }
  impl->pending.ticks.reserve(2048);
  Impl* raw = impl.get();
  impl->thread = std::thread([raw] { raw->run(); });
  return std::unique_ptr<RunFileWriter>(new RunFileWriter(std::move(impl)));
}

RunFileWriter::~RunFileWriter() {
  if (!impl_ || impl_->finishResult) return;
  impl_->stopThread();
  // Not finished by the owner: the run did not end cleanly.
  if (impl_->db) (void)impl_->setStatus(RunStatus::Interrupted, "writer destroyed without finish()", true);
}

void RunFileWriter::appendTick(const TickRecord& tick) {
  std::lock_guard lock(impl_->m);
  if (!impl_->closed) impl_->pending.ticks.push_back(tick);
}
void RunFileWriter::appendTicks(const std::vector<TickRecord>& ticks) {
  std::lock_guard lock(impl_->m);
  if (!impl_->closed) impl_->pending.ticks.insert(impl_->pending.ticks.end(), ticks.begin(), ticks.end());
}
void RunFileWriter::appendFrame(const FrameRecord& frame) {
  std::lock_guard lock(impl_->m);
  if (!impl_->closed) impl_->pending.frames.push_back(frame);
}
void RunFileWriter::appendFrames(const std::vector<FrameRecord>& frames) {
  std::lock_guard lock(impl_->m);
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

Status RunFileWriter::finish(RunStatus status, const std::string& reason) {
  if (impl_->finishResult) return *impl_->finishResult;
  {
    std::lock_guard lock(impl_->m);
    impl_->closed = true;
  }
  impl_->stopThread();  // drains everything queued before `closed`
  Status result = impl_->firstError;
  if (status == RunStatus::Running || status == RunStatus::Interrupted) status = RunStatus::Failed;
  if (impl_->finalParameters) {
    Statement up(impl_->db, "UPDATE run SET parameters = ? WHERE id = 1");
    const std::string params = impl_->finalParameters->dump();
    if (!up.ok() || sqlite3_bind_text(up.get(), 1, params.c_str(), -1, SQLITE_TRANSIENT) != SQLITE_OK ||
        sqlite3_step(up.get()) != SQLITE_DONE) {
      if (result.ok()) result = Status::fail("run_file_write", impl_->dbError("update parameters"));
    } else {
      impl_->provenance.parameters = *impl_->finalParameters;
    }
  }
  Status st = impl_->setStatus(status, reason, true);
  if (result.ok() && !st.ok()) result = st;
  impl_->insTick = {};
  impl_->insFrame = {};
  impl_->insTarget = {};
  impl_->insEvent = {};
  std::string err;
  // A finished run is one self-contained file: fold the WAL back in, leave WAL mode.
  if (!impl_->exec("PRAGMA wal_checkpoint(TRUNCATE); PRAGMA journal_mode = DELETE;", err) && result.ok()) {
    result = Status::fail("run_file_write", "cannot close run file '" + impl_->path.string() + "': " + err);
  }
  if (sqlite3_close(impl_->db) != SQLITE_OK && result.ok()) {
    result = Status::fail("run_file_write", impl_->dbError("cannot close"));
  }
  impl_->db = nullptr;
  impl_->finishResult = result;
  return result;
}

const RunProvenance& RunFileWriter::provenance() const { return impl_->provenance; }
const std::filesystem::path& RunFileWriter::path() const { return impl_->path; }

}  // namespace mtp
