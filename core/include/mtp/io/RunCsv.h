#pragma once
// CSV export of a run file's time series at full rate. Every header names the quantity and its
// unit ("x_desired [µm]"); numbers are C locale, shortest round-trip; NaN is an empty cell.

#include <ostream>
#include <string>

#include "mtp/base/Result.h"
#include "mtp/io/RunFileReader.h"

namespace mtp {

/// Tables a run exports to CSV.
enum class RunCsvTable { Auto, Ticks, Frames, Targets, Events };

/// Parses "auto", "ticks", "frames", "targets", "events"; false otherwise.
bool parseRunCsvTable(const std::string& name, RunCsvTable& out);

/// A text cell: quoted when it holds a separator, quote or line break (RFC 4180); a cell starting
/// with = + - @ (formula in a spreadsheet) gets a leading apostrophe, unless it is a plain number.
std::string csvTextCell(const std::string& text);

/// Writes `table` of `run` as CSV to `out`. Auto: ticks when the run has any, else frames.
/// Returns the number of data rows written, or the reader's error, or IoErrc::OutputWrite when the
/// stream failed (disk full: the caller must not keep the file).
Result<long long> writeRunCsv(const RunFileReader& run, RunCsvTable table, std::ostream& out);

}  // namespace mtp
