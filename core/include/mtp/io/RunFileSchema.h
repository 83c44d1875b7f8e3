#pragma once
// The .mtprun file format, schema version 3 (SQLite 3; PRAGMA application_id = 'MTPR',
// PRAGMA user_version = schema version; WAL while written, rollback-journal once finished).
//
//   run(id = 1, uuid, kind, protocol, path_name, program_version, git_hash, host, pid,
//       simulated, start_utc, stop_utc, status, reason, profile, calibration_ids, parameters)
//       — one row; profile/calibration_ids/parameters are JSON text; status is toString(RunStatus).
//   ticks(seq, t_s, {x,y}_{desired_um, reference_um, model_um, measured_um, correction_um,
//         feedback_um, voltage_v, encoder_um, true_um}, theta_measured_rad, theta_true_rad, quality,
//         x_predictor_error_um, y_predictor_error_um)
//         — version 1 files lack the two predictor-error columns; they read as NaN (not recorded).
//   frames(seq, t_s, ready_t_s, ok, x_px, y_px, theta_rad, x_um, y_um, quality, residual_px,
//          iterations, error, sigma_x_um, sigma_y_um, sigma_theta_rad, cov_xx_px2, cov_xy_px2,
//          cov_xt_px_rad, cov_yy_px2, cov_yt_px_rad, cov_tt_rad2)
//         — the estimator's per-frame σ and covariance (FrameRecord); version 1 and 2 files lack
//         those columns, they read as NaN (not recorded).
//   targets(seq, t_s, stripe_index, row_index, x_um, y_um, theta_rad, fine_x_um, fine_y_um,
//           offset_code)
//   events(seq, t_s, kind, text)
// seq is the order of writing. REAL columns hold NULL for NaN ("not available").
// Internal to core/io: the writer and the reader share these helpers.

#include <sqlite3.h>

#include <cmath>
#include <string>

namespace mtp::runfile {

/// DDL of schema version 3 (executed in the transaction that creates the file).
inline constexpr const char* kSchemaSql = R"sql(
CREATE TABLE run(
  id INTEGER PRIMARY KEY CHECK (id = 1), uuid TEXT NOT NULL, kind TEXT NOT NULL,
  protocol TEXT NOT NULL, path_name TEXT NOT NULL, program_version TEXT NOT NULL,
  git_hash TEXT NOT NULL, host TEXT NOT NULL, pid INTEGER NOT NULL, simulated INTEGER NOT NULL,
  start_utc TEXT NOT NULL, stop_utc TEXT, status TEXT NOT NULL, reason TEXT NOT NULL,
  profile TEXT NOT NULL, calibration_ids TEXT NOT NULL, parameters TEXT NOT NULL);
CREATE TABLE ticks(
  seq INTEGER PRIMARY KEY, t_s REAL,
  x_desired_um REAL, x_reference_um REAL, x_model_um REAL, x_measured_um REAL,
  x_correction_um REAL, x_feedback_um REAL, x_voltage_v REAL, x_encoder_um REAL, x_true_um REAL,
  y_desired_um REAL, y_reference_um REAL, y_model_um REAL, y_measured_um REAL,
  y_correction_um REAL, y_feedback_um REAL, y_voltage_v REAL, y_encoder_um REAL, y_true_um REAL,
  theta_measured_rad REAL, theta_true_rad REAL, quality REAL,
  x_predictor_error_um REAL, y_predictor_error_um REAL);
CREATE TABLE frames(
  seq INTEGER PRIMARY KEY, t_s REAL, ready_t_s REAL, ok INTEGER, x_px REAL, y_px REAL,
  theta_rad REAL, x_um REAL, y_um REAL, quality REAL, residual_px REAL, iterations INTEGER,
  error TEXT, sigma_x_um REAL, sigma_y_um REAL, sigma_theta_rad REAL, cov_xx_px2 REAL,
  cov_xy_px2 REAL, cov_xt_px_rad REAL, cov_yy_px2 REAL, cov_yt_px_rad REAL, cov_tt_rad2 REAL);
CREATE TABLE targets(
  seq INTEGER PRIMARY KEY, t_s REAL, stripe_index INTEGER, row_index INTEGER, x_um REAL,
  y_um REAL, theta_rad REAL, fine_x_um REAL, fine_y_um REAL, offset_code INTEGER);
CREATE TABLE events(seq INTEGER PRIMARY KEY, t_s REAL, kind TEXT, text TEXT);
)sql";

/// Columns of `ticks` in schema version 1, in the order the writer binds and the reader reads them (22).
inline constexpr const char* kTickColumnsV1 =
    "t_s, x_desired_um, x_reference_um, x_model_um, x_measured_um, x_correction_um, x_feedback_um, x_voltage_v, "
    "x_encoder_um, x_true_um, y_desired_um, y_reference_um, y_model_um, y_measured_um, y_correction_um, y_feedback_um, "
    "y_voltage_v, y_encoder_um, y_true_um, theta_measured_rad, theta_true_rad, quality";
/// Columns of `ticks` in schema version 2: version 1's, then the predictor error (24).
inline constexpr const char* kTickColumns =
    "t_s, x_desired_um, x_reference_um, x_model_um, x_measured_um, x_correction_um, x_feedback_um, x_voltage_v, "
    "x_encoder_um, x_true_um, y_desired_um, y_reference_um, y_model_um, y_measured_um, y_correction_um, y_feedback_um, "
    "y_voltage_v, y_encoder_um, y_true_um, theta_measured_rad, theta_true_rad, quality"
    ", x_predictor_error_um, y_predictor_error_um";
inline constexpr int kTickAxisColumns = 9;  ///< Per-axis columns, X block then Y block.

/// Columns of `frames` in schema versions 1 and 2 (12).
inline constexpr const char* kFrameColumnsV2 =
    "t_s, ready_t_s, ok, x_px, y_px, theta_rad, x_um, y_um, quality, residual_px, iterations, error";
/// Columns of `frames` in schema version 3: version 2's, then the σ and covariance (21).
inline constexpr const char* kFrameColumns =
    "t_s, ready_t_s, ok, x_px, y_px, theta_rad, x_um, y_um, quality, residual_px, iterations, error"
    ", sigma_x_um, sigma_y_um, sigma_theta_rad, cov_xx_px2, cov_xy_px2, cov_xt_px_rad, cov_yy_px2, cov_yt_px_rad"
    ", cov_tt_rad2";

/// Binds a double; NaN becomes NULL (SQLite would do so silently; this makes it explicit).
inline int bindReal(sqlite3_stmt* s, int i, double v) {
  return std::isnan(v) ? sqlite3_bind_null(s, i) : sqlite3_bind_double(s, i, v);
}
/// Reads a REAL column; NULL reads as NaN.
inline double columnReal(sqlite3_stmt* s, int i) {
  return sqlite3_column_type(s, i) == SQLITE_NULL ? std::nan("") : sqlite3_column_double(s, i);
}
/// Reads a TEXT column; NULL reads as "".
inline std::string columnText(sqlite3_stmt* s, int i) {
  const auto* p = reinterpret_cast<const char*>(sqlite3_column_text(s, i));
  return p ? std::string(p, static_cast<std::size_t>(sqlite3_column_bytes(s, i))) : std::string();
}

/// Owns a prepared statement.
class Statement {
 public:
  Statement() = default;
  Statement(sqlite3* db, const char* sql) { rc_ = sqlite3_prepare_v2(db, sql, -1, &s_, nullptr); }
  ~Statement() { sqlite3_finalize(s_); }
  Statement(Statement&& o) noexcept : s_(o.s_), rc_(o.rc_) { o.s_ = nullptr; }
  Statement& operator=(Statement&& o) noexcept {
    std::swap(s_, o.s_);
    rc_ = o.rc_;
    return *this;
  }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  bool ok() const { return rc_ == SQLITE_OK && s_ != nullptr; }
  int prepareCode() const { return rc_; }
  sqlite3_stmt* get() const { return s_; }

 private:
  sqlite3_stmt* s_ = nullptr;
  int rc_ = SQLITE_ERROR;
};

}  // namespace mtp::runfile
