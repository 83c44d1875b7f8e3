#pragma once
// Builds the report model (mtp/io/RunReport.h) of a run file, by the run's kind, with the
// chapter-4 statistics of mtp/analysis/Statistics.h. Plain C++ (no Qt); any thread.

#include "mtp/base/Result.h"
#include "mtp/io/RunFileReader.h"
#include "mtp/io/RunReport.h"

namespace mtp {

/// Builds the report of `run` by its kind: trajectory (Fig 6.30: path, largest deviations,
/// velocity, predictor error, deviation statistics, controller settings), resolution (Table 4.5,
/// Fig 4.15–4.17: 6σ, normal probability plots, distributions), displacement (Tables 4.2/4.3,
/// Fig 4.13: steps and regression), point_to_point (ISO 230-2 accuracy, repeatability, reversal
/// per axis); other kinds get provenance and time series. Errors: the reader's read errors.
Result<RunReport> buildRunReport(const RunFileReader& run);

}  // namespace mtp
