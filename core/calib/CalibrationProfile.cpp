#include "mtp/calib/CalibrationProfile.h"

#include "mtp/io/ProfileSchema.h"
#include "mtp/io/RunFileWriter.h"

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
    return Result<CalibrationRecord>::fail("nothing_to_save", report.kind + " is a check: it proposes no profile values");
  migrateProfile(doc);
  return applyCalibration(doc, makeCalibrationRecord(report, source, simulated));
}

Status writeCalibrationRun(const std::filesystem::path& file, const CalibrationReport& report, const Setup& setup,
                           bool simulated, const std::string& programVersion, const std::string& gitHash) {
  RunProvenance p;
  p.program_version = programVersion;
  p.git_hash = gitHash;
  p.kind = "calibration";
  p.path_name = report.kind;
  p.profile = toJson(setup);
  try {
    p.calibration_ids = activeCalibrationIds(setup.document);
  } catch (...) {
  }
  p.parameters = report.result;
  p.simulated = simulated;
  RunFileWriterOptions o;
  o.overwrite = true;
  auto w = RunFileWriter::open(file, p, o);
  if (!w) return w.error();
  for (const auto& line : report.summary) (*w)->appendEvent(0.0, "info", line);
  (*w)->appendEvent(0.0, "calibration_result", report.result.dump());
  return (*w)->finish(RunStatus::Success);
}

}  // namespace mtp
