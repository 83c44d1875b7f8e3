// RunFileReader: opens a .mtprun read-only, validates it is one, reads records in written order.
#include "mtp/io/RunFileReader.h"

#include <array>
#include <type_traits>

#include "mtp/io/IoErrc.h"
#include "mtp/io/JsonDepthLimit.h"
#include "mtp/io/RunFileSchema.h"
#include "mtp/io/RunFileWriter.h"

namespace mtp {
namespace {

using runfile::columnReal;
using runfile::columnText;
using runfile::Statement;

/// A JSON column; `fallback` when it is not JSON or nests too deep (a hostile file).
nlohmann::json parseJson(const std::string& text, nlohmann::json fallback) {
  auto j = parseJsonDepthLimited(text);
  return j ? std::move(*j) : fallback;
}

}  // namespace

struct RunFileReader::Impl {
  std::filesystem::path path;
  sqlite3* db = nullptr;
  RunFileSummary summary;
  RunProvenance provenance;
  ~Impl() {
    if (db) sqlite3_close(db);
  }
  Error damaged(const std::string& what) const {
    return Error{IoErrc::RunFileDamaged,
                 "run file '" + path.string() + "' is damaged (" + what + ": " + (db ? sqlite3_errmsg(db) : "") + ")"};
  }
  /// Runs `sql`, calling row(stmt) per row; a row callback returning bool stops the query early
  /// on false. False on an SQLite error.
  template <typename F>
  bool query(const char* sql, F&& row) const {
    Statement s(db, sql);
    if (!s.ok()) return false;
    int rc = SQLITE_ROW;
    while ((rc = sqlite3_step(s.get())) == SQLITE_ROW) {
      if constexpr (std::is_same_v<decltype(row(s.get())), bool>) {
        if (!row(s.get())) return true;
      } else {
        row(s.get());
      }
    }
    return rc == SQLITE_DONE;
  }
};

RunFileReader::RunFileReader(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
RunFileReader::RunFileReader(RunFileReader&&) noexcept = default;
RunFileReader& RunFileReader::operator=(RunFileReader&&) noexcept = default;
RunFileReader::~RunFileReader() = default;

namespace {

// A foreign file is hostile input: no schema code runs on our behalf (defensive mode, untrusted
// schema), and a statement may not grow without bound.
void harden(sqlite3* db) {
  sqlite3_busy_timeout(db, 2000);
  sqlite3_db_config(db, SQLITE_DBCONFIG_DEFENSIVE, 1, nullptr);
  sqlite3_db_config(db, SQLITE_DBCONFIG_TRUSTED_SCHEMA, 0, nullptr);
  sqlite3_limit(db, SQLITE_LIMIT_SQL_LENGTH, 100000);
  sqlite3_limit(db, SQLITE_LIMIT_EXPR_DEPTH, 100);
  sqlite3_limit(db, SQLITE_LIMIT_COMPOUND_SELECT, 10);
}

}  // namespace

Result<RunFileReader> RunFileReader::open(const std::filesystem::path& path) {
  using R = Result<RunFileReader>;
  const std::string name = "'" + path.string() + "'";
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    return R::fail(IoErrc::RunFileMissing, "run file " + name + " does not exist or is not a regular file");
  }
  if (std::filesystem::file_size(path, ec) == 0) {
    return R::fail(IoErrc::RunFileNotSqlite, name + " is not an MTP run file (empty file)");
  }
  // Whether a writer is live, asked before the status is read: a writer that finishes meanwhile
  // has written its final status by the time it lets go of the lock.
  const bool live = RunFileWriter::isLive(path);
  auto impl = std::make_unique<Impl>();
  impl->path = path;
  if (sqlite3_open_v2(path.c_str(), &impl->db, SQLITE_OPEN_READONLY | SQLITE_OPEN_NOMUTEX, nullptr) != SQLITE_OK) {
    return R::fail(IoErrc::RunFileNotSqlite, "cannot open run file " + name + ": " + sqlite3_errmsg(impl->db));
  }
  harden(impl->db);
  std::int64_t appId = 0;
  auto readAppId = [&] {
    return impl->query("PRAGMA application_id", [&](sqlite3_stmt* s) { appId = sqlite3_column_int64(s, 0); });
  };
  bool read = readAppId();
  // A writer killed mid-commit leaves a WAL (or journal) that must be recovered before the file
  // can be read, and a read-only connection may not recover it (SQLITE_READONLY_RECOVERY /
  // _ROLLBACK). With no writer live, open it read-write once: SQLite keeps every committed
  // transaction and drops the torn one, exactly what the next writer's open would do.
  if (!read && !live && sqlite3_errcode(impl->db) == SQLITE_READONLY) {
    sqlite3_close(impl->db);
    impl->db = nullptr;
    if (sqlite3_open_v2(path.c_str(), &impl->db, SQLITE_OPEN_READWRITE | SQLITE_OPEN_NOMUTEX, nullptr) != SQLITE_OK)
      return R::fail(IoErrc::RunFileNotSqlite, "cannot open run file " + name + ": " + sqlite3_errmsg(impl->db));
    harden(impl->db);
    read = readAppId();
  }
  if (!read) {
    const int code = sqlite3_errcode(impl->db);
    if (code == SQLITE_NOTADB || code == SQLITE_CORRUPT) {
      return R::fail(IoErrc::RunFileNotSqlite,
                     name + " is not an MTP run file (not an SQLite database, or its header is damaged)");
    }
    return R::fail(IoErrc::RunFileNotSqlite, "cannot read run file " + name + ": " + sqlite3_errmsg(impl->db));
  }
  if (appId != RunFileWriter::kApplicationId) {
    return R::fail(IoErrc::RunFileForeign, name + " is an SQLite database but not an MTP run file");
  }
  int version = 0;
  impl->query("PRAGMA user_version", [&](sqlite3_stmt* s) { version = sqlite3_column_int(s, 0); });
  if (version > RunFileWriter::kSchemaVersion) {
    return R::fail(IoErrc::RunFileNewer, "run file " + name + " has schema version " + std::to_string(version) +
                                             "; this program reads up to version " +
                                             std::to_string(RunFileWriter::kSchemaVersion) + " (update mtp)");
  }
  if (version < 1) return R::fail(IoErrc::RunFileDamaged, "run file " + name + " has no schema version");
  // The writer makes tables and indexes only: a view or trigger (a `ticks` that is a recursive
  // view would make every read loop without bound) means the file was not written by us.
  std::string foreign;
  const bool schemaOk = impl->query(
      "SELECT type, name FROM sqlite_master WHERE type NOT IN ('table', 'index') OR sql LIKE 'CREATE VIRTUAL%'",
      [&](sqlite3_stmt* s) {
        if (foreign.empty()) foreign = columnText(s, 0) + " '" + columnText(s, 1) + "'";
      });
  if (!schemaOk) return R(impl->damaged("schema unreadable"));
  if (!foreign.empty())
    return R::fail(IoErrc::RunFileForeign, "run file " + name + " has a " + foreign +
                                               ", which MTP run files never contain (refused: it could run arbitrary "
                                               "queries)");
  for (const char* table : {"run", "ticks", "frames", "targets", "events"}) {
    bool present = false;
    Statement s(impl->db, "SELECT 1 FROM sqlite_master WHERE type = 'table' AND name = ?1");
    if (s.ok()) {
      sqlite3_bind_text(s.get(), 1, table, -1, SQLITE_STATIC);
      present = sqlite3_step(s.get()) == SQLITE_ROW;
    }
    if (!present) return R::fail(IoErrc::RunFileDamaged, "run file " + name + " has no table '" + table + "'");
  }

  RunFileSummary& sum = impl->summary;
  RunProvenance& p = impl->provenance;
  sum.file = path.string();
  sum.schema_version = version;
  bool haveRun = false;
  std::string status;
  const bool ok = impl->query(
      "SELECT uuid, kind, protocol, path_name, program_version, git_hash, host, pid, simulated, start_utc,"
      " stop_utc, status, reason, profile, calibration_ids, parameters FROM run WHERE id = 1",
      [&](sqlite3_stmt* s) {
        haveRun = true;
        p.uuid = columnText(s, 0);
        p.kind = columnText(s, 1);
        p.protocol = columnText(s, 2);
        p.path_name = columnText(s, 3);
        p.program_version = columnText(s, 4);
        p.git_hash = columnText(s, 5);
        p.host = columnText(s, 6);
        p.simulated = sqlite3_column_int(s, 8) != 0;
        p.start_utc = columnText(s, 9);
        sum.stop_utc = columnText(s, 10);
        status = columnText(s, 11);
        sum.reason = columnText(s, 12);
        p.profile = parseJson(columnText(s, 13), nlohmann::json::object());
        const auto ids = parseJson(columnText(s, 14), nlohmann::json::array());
        if (ids.is_array()) {
          for (const auto& id : ids) {
            if (id.is_string()) p.calibration_ids.push_back(id.get<std::string>());
          }
        }
        p.parameters = parseJson(columnText(s, 15), nlohmann::json::object());
      });
  if (!ok) return R(impl->damaged("run table unreadable"));
  if (!haveRun) return R::fail(IoErrc::RunFileDamaged, "run file " + name + " has no provenance row");
  if (!parseRunStatus(status, sum.status)) {
    return R::fail(IoErrc::RunFileDamaged, "run file " + name + " has unknown status '" + status + "'");
  }
  if (sum.status == RunStatus::Running && !live) {
    sum.status = RunStatus::Interrupted;
    if (sum.reason.empty()) sum.reason = "the writing process ended without closing the run";
  }
  sum.uuid = p.uuid;
  sum.kind = p.kind;
  sum.protocol = p.protocol;
  sum.path_name = p.path_name;
  sum.start_utc = p.start_utc;
  const std::array<std::pair<const char*, std::int64_t*>, 4> counts{{{"SELECT count(*) FROM ticks", &sum.samples},
                                                                     {"SELECT count(*) FROM frames", &sum.frames},
                                                                     {"SELECT count(*) FROM targets", &sum.targets},
                                                                     {"SELECT count(*) FROM events", &sum.events}}};
  for (const auto& c : counts) {
    std::int64_t* out = c.second;
    if (!impl->query(c.first, [out](sqlite3_stmt* s) { *out = sqlite3_column_int64(s, 0); })) {
      return R(impl->damaged(std::string("cannot count: ") + c.first));
    }
  }
  return RunFileReader(std::move(impl));
}

const RunFileSummary& RunFileReader::summary() const { return impl_->summary; }
const RunProvenance& RunFileReader::provenance() const { return impl_->provenance; }

Result<std::vector<TickRecord>> RunFileReader::ticks() const {
  std::vector<TickRecord> out;
  out.reserve(static_cast<std::size_t>(impl_->summary.samples));
  auto read = forEachTick([&](const TickRecord& t) {
    out.push_back(t);
    return true;
  });
  if (!read.ok()) return read.error();
  return out;
}

Status RunFileReader::forEachTick(const std::function<bool(const TickRecord&)>& visit) const {
  // Schema version 1 has no predictor-error columns: those stay NaN ("not recorded").
  const bool withPredictorError = impl_->summary.schema_version >= 2;
  const std::string sql = std::string("SELECT ") +
                          (withPredictorError ? runfile::kTickColumns : runfile::kTickColumnsV1) +
                          " FROM ticks ORDER BY seq";
  const bool ok = impl_->query(sql.c_str(), [&](sqlite3_stmt* s) {
    TickRecord t;
    t.t_s = columnReal(s, 0);
    for (int a = 0; a < 2; ++a) {
      AxisTick& x = t.axis(a);
      int o = 1 + a * runfile::kTickAxisColumns;
      for (double* v : {&x.desired_um, &x.reference_um, &x.model_um, &x.measured_um, &x.correction_um, &x.feedback_um,
                        &x.voltage_v, &x.encoder_um, &x.true_um}) {
        *v = columnReal(s, o++);
      }
    }
    t.theta_measured_rad = columnReal(s, 19);
    t.theta_true_rad = columnReal(s, 20);
    t.quality = columnReal(s, 21);
    if (withPredictorError) {
      t.x.predictor_error_um = columnReal(s, 22);
      t.y.predictor_error_um = columnReal(s, 23);
    }
    return visit(t);
  });
  if (!ok) return impl_->damaged("ticks unreadable");
  return Ok{};
}

Result<std::vector<FrameRecord>> RunFileReader::frames() const {
  std::vector<FrameRecord> out;
  out.reserve(static_cast<std::size_t>(impl_->summary.frames));
  auto read = forEachFrame([&](const FrameRecord& f) {
    out.push_back(f);
    return true;
  });
  if (!read.ok()) return read.error();
  return out;
}

Status RunFileReader::forEachFrame(const std::function<bool(const FrameRecord&)>& visit) const {
  // Schema versions 1 and 2 have no σ / covariance columns: those stay NaN ("not recorded").
  const bool withSigma = impl_->summary.schema_version >= 3;
  const std::string sql = std::string("SELECT ") + (withSigma ? runfile::kFrameColumns : runfile::kFrameColumnsV2) +
                          " FROM frames ORDER BY seq";
  const bool ok = impl_->query(sql.c_str(), [&](sqlite3_stmt* s) {
    FrameRecord f;
    f.t_s = columnReal(s, 0);
    f.ready_t_s = columnReal(s, 1);
    f.ok = sqlite3_column_int(s, 2) != 0;
    f.x_px = columnReal(s, 3);
    f.y_px = columnReal(s, 4);
    f.theta_rad = columnReal(s, 5);
    f.x_um = columnReal(s, 6);
    f.y_um = columnReal(s, 7);
    f.quality = columnReal(s, 8);
    f.residual_px = columnReal(s, 9);
    f.iterations = sqlite3_column_int(s, 10);
    f.error = columnText(s, 11);
    if (withSigma) {
      f.sigma_x_um = columnReal(s, 12);
      f.sigma_y_um = columnReal(s, 13);
      f.sigma_theta_rad = columnReal(s, 14);
      for (int k = 0; k < 6; ++k) f.cov_px[k] = columnReal(s, 15 + k);
    }
    return visit(f);
  });
  if (!ok) return impl_->damaged("frames unreadable");
  return Ok{};
}

Result<std::vector<TargetRecord>> RunFileReader::targets() const {
  std::vector<TargetRecord> out;
  const bool ok = impl_->query(
      "SELECT t_s, stripe_index, row_index, x_um, y_um, theta_rad, fine_x_um, fine_y_um, offset_code"
      " FROM targets ORDER BY seq",
      [&](sqlite3_stmt* s) {
        TargetRecord t;
        t.t_s = columnReal(s, 0);
        t.stripe_index = sqlite3_column_int(s, 1);
        t.row_index = sqlite3_column_int(s, 2);
        t.x_um = columnReal(s, 3);
        t.y_um = columnReal(s, 4);
        t.theta_rad = columnReal(s, 5);
        t.fine_x_um = columnReal(s, 6);
        t.fine_y_um = columnReal(s, 7);
        t.offset_code = sqlite3_column_int64(s, 8);
        out.push_back(t);
      });
  if (!ok) return impl_->damaged("targets unreadable");
  return out;
}

Result<std::vector<EventRecord>> RunFileReader::events() const {
  std::vector<EventRecord> out;
  const bool ok = impl_->query("SELECT t_s, kind, text FROM events ORDER BY seq", [&](sqlite3_stmt* s) {
    out.push_back(EventRecord{columnReal(s, 0), columnText(s, 1), columnText(s, 2)});
  });
  if (!ok) return impl_->damaged("events unreadable");
  return out;
}

}  // namespace mtp
