#include "mtp/calib/CalibrationProfile.h"

#include "mtp/calib/CalibErrc.h"
#include "mtp/io/ProfileSchema.h"

namespace mtp {

CalibrationRecord makeCalibrationRecord(const CalibrationReport& report, const std::string& source, bool simulated) {
  CalibrationRecord r;
  r.kind = report.kind;
  r.values = report.profileValues;
  r.figures = report.figures;
  r.figures["summary"] = report.summary;
  r.source = source;
  r.simulated = simulated;
  return r;
}

Result<CalibrationRecord> acceptCalibration(nlohmann::json& doc, const CalibrationReport& report,
                                            const std::string& source, bool simulated) {
  if (!report.profileValues.is_object() || report.profileValues.empty())
    return Result<CalibrationRecord>::fail(CalibErrc::NothingToSave,
                                           report.kind + " is a check: it proposes no profile values");
  migrateProfile(doc);
  return applyCalibration(doc, makeCalibrationRecord(report, source, simulated));
}

}  // namespace mtp
