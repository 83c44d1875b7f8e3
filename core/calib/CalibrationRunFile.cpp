#include "mtp/calib/CalibrationRunFile.h"

#include <array>
#include <cstdio>
#include <ctime>

#include "mtp/calib/CalibErrc.h"
#include "mtp/io/ProfileCalibration.h"

namespace mtp {

Result<CalibrationRunFile> CalibrationRunFile::open(const std::filesystem::path& file, const CalibrationRunInfo& info,
                                                    const Setup& setup, bool overwrite) {
  RunProvenance p;
  p.program_version = info.programVersion;
  p.git_hash = info.gitHash;
  p.kind = "calibration";
  p.path_name = info.kind;
  p.profile = toJson(setup);
  p.calibration_ids = activeCalibrationIds(setup.calibrations);
  p.parameters = {{"calibration", info.kind}, {"source", info.source}, {"settings", info.settings}};
  if (!info.conditions.empty()) p.parameters["conditions"] = toJson(info.conditions);
  p.simulated = info.simulated;
  RunFileWriterOptions o;
  o.overwrite = overwrite;
  auto w = RunFileWriter::open(file, p, o);
  if (!w) return w.error();
  CalibrationRunFile r;
  r.writer_ = std::move(*w);
  r.path_ = file;
  r.settings_ = p.parameters;
  r.start_ = std::chrono::steady_clock::now();
  r.writer_->appendEvent(0.0, "phase", "start " + info.kind + " (" + info.source + ")");
  return r;
}

CalibrationRunFile::~CalibrationRunFile() = default;

double CalibrationRunFile::elapsedS() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void CalibrationRunFile::phase(const std::string& name) {
  if (!writer_ || name == lastPhase_) return;
  lastPhase_ = name;
  writer_->appendEvent(elapsedS(), "phase", name);
}

Status CalibrationRunFile::record(const Result<CalibrationReport>& outcome) {
  if (!writer_)
    return Status::fail(CalibErrc::RunFileClosed, "calibration run file '" + path_.string() + "' is already closed");
  const double t = elapsedS();
  Status st = Ok{};
  if (outcome.ok()) {
    const CalibrationReport& report = outcome.value();
    for (const auto& line : report.summary) writer_->appendEvent(t, "info", line);
    writer_->appendEvent(t, "calibration_result", report.result.dump());
    nlohmann::json params = report.result.is_object() ? report.result : nlohmann::json{{"result", report.result}};
    params["calibration"] = settings_.value("calibration", std::string());
    params["source"] = settings_.value("source", std::string());
    params["settings"] = settings_.value("settings", nlohmann::json::object());
    if (settings_.contains("conditions")) params["conditions"] = settings_["conditions"];
    if (!report.profileValues.empty()) params["proposed_profile_values"] = report.profileValues;
    writer_->setFinalParameters(std::move(params));
    st = writer_->finish(RunStatus::Success);
  } else {
    const Error& e = outcome.error();
    const bool cancelled = e.code == CalibErrc::Cancelled;
    writer_->appendEvent(t, cancelled ? "info" : "fault", e.text());
    st = writer_->finish(cancelled ? RunStatus::Aborted : RunStatus::Failed, e.text());
  }
  writer_.reset();
  return st;
}

nlohmann::json calibrationSettingsJson(const CalibrationSettings& s) {
  return {{"frames", s.frames},
          {"repeats", s.repeats},
          {"axis", s.axis == 0 ? "x" : "y"},
          {"angles", s.angles},
          {"cross_check", s.crossCheck}};
}

std::filesystem::path calibrationRunFileName(const std::filesystem::path& dir, const std::string& kind) {
  const auto now = std::chrono::system_clock::now();
  const std::time_t secs = std::chrono::system_clock::to_time_t(now);
  const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count() % 1000;
  std::tm tm{};
  gmtime_r(&secs, &tm);
  std::array<char, 64> stamp{};
  std::snprintf(stamp.data(), stamp.size(), "%04d%02d%02d-%02d%02d%02d-%03d", tm.tm_year + 1900, tm.tm_mon + 1,
                tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec, static_cast<int>(ms));
  const std::string base = "calibration-" + kind + "-" + stamp.data();
  std::filesystem::path p = dir / (base + ".mtprun");
  std::error_code ec;
  for (int i = 2; std::filesystem::exists(p, ec) && i < 1000; ++i)
    p = dir / (base + "-" + std::to_string(i) + ".mtprun");
  return p;
}

}  // namespace mtp
