#pragma once
// From a finished calibration to the profile and the records: the calibration record (date, id,
// values, justifying figures), accepting it into a profile document (the previous calibration stays
// restorable, io/ProfileCalibration.h). The session's run file: CalibrationRunFile.h.

#include <string>

#include "mtp/base/Result.h"
#include "mtp/calib/CalibrationReport.h"
#include "mtp/io/ProfileCalibration.h"
#include "mtp/io/Setup.h"

namespace mtp {

/// The record for `report` (id and date are filled by applyCalibration()).
CalibrationRecord makeCalibrationRecord(const CalibrationReport& report, const std::string& source, bool simulated);

/// Applies `report` to `doc` (migrated to the current schema first). Error CalibErrc::NothingToSave for a
/// check that proposes no values, else applyCalibration()'s errors.
Result<CalibrationRecord> acceptCalibration(nlohmann::json& doc, const CalibrationReport& report,
                                            const std::string& source, bool simulated);

}  // namespace mtp
