#pragma once
// Builds the report model (mtp/io/RunReport.h) of a run file, by the run's kind, with the
// chapter-4 statistics of mtp/analysis/Statistics.h. Plain C++ (no Qt); any thread.

#include "mtp/base/Result.h"
#include "mtp/calib/CalibrationResults.h"
#include "mtp/io/RunFileReader.h"
#include "mtp/io/RunReport.h"

namespace mtp {

/// What the person exporting a report adds to it.
struct ReportOptions {
  /// Operator and environment: each field entered here replaces the run file's "conditions".
  CalibrationConditions conditions;
};

/// Builds the report of `run` by its kind: trajectory (Fig 6.30: path, largest deviations,
/// velocity, predictor error, deviation statistics, controller settings), resolution (Table 4.5,
/// Fig 4.15–4.17: 6σ, normal probability plots, distributions), displacement (Tables 4.2/4.3,
/// Fig 4.13: steps and regression), point_to_point (ISO 230-2 accuracy, repeatability, reversal
/// per axis), iso230_2 (`mtp iso230`: the ISO 230-2 quantities with U from analysis/Iso2302 and
/// the error-versus-position chart), calibration (results: values with u and U (k = 2), checks against the tolerances
/// of the run's profile or the defaults, operator and environment; CalibrationResults.h); other
/// kinds get provenance and time series. Errors: the reader's read errors; CalibErrc::CalibrationTolerance
/// for a profile tolerance that is not a number.
Result<RunReport> buildRunReport(const RunFileReader& run, const ReportOptions& options = {});

}  // namespace mtp
