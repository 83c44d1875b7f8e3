// Run record value types: status names, NaN-aware equality, run-info JSON.
#include "mtp/io/RunRecords.h"

#include <array>
#include <utility>

namespace mtp {
namespace {

constexpr std::array<std::pair<RunStatus, const char*>, 6> kStatusNames{{
    {RunStatus::Running, "running"},
    {RunStatus::Success, "success"},
    {RunStatus::Aborted, "aborted"},
    {RunStatus::Failed, "failed"},
    {RunStatus::Interrupted, "interrupted"},
    {RunStatus::Stopped, "stopped"},
}};

/// Equal, or both NaN ("not available" compares equal to itself).
bool sameValue(double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); }

}  // namespace

std::string toString(RunStatus status) {
  for (const auto& [s, name] : kStatusNames) {
    if (s == status) return name;
  }
  return "interrupted";
}

bool parseRunStatus(const std::string& name, RunStatus& out) {
  for (const auto& [s, n] : kStatusNames) {
    if (name == n) {
      out = s;
      return true;
    }
  }
  return false;
}

bool AxisTick::operator==(const AxisTick& o) const {
  return sameValue(desired_um, o.desired_um) && sameValue(reference_um, o.reference_um) &&
         sameValue(model_um, o.model_um) && sameValue(measured_um, o.measured_um) &&
         sameValue(correction_um, o.correction_um) && sameValue(feedback_um, o.feedback_um) &&
         sameValue(voltage_v, o.voltage_v) && sameValue(encoder_um, o.encoder_um) && sameValue(true_um, o.true_um) &&
         sameValue(predictor_error_um, o.predictor_error_um);
}

bool TickRecord::operator==(const TickRecord& o) const {
  return sameValue(t_s, o.t_s) && x == o.x && y == o.y && sameValue(theta_measured_rad, o.theta_measured_rad) &&
         sameValue(theta_true_rad, o.theta_true_rad) && sameValue(quality, o.quality);
}

bool FrameRecord::operator==(const FrameRecord& o) const {
  return t_s == o.t_s && sameValue(ready_t_s, o.ready_t_s) && ok == o.ok && x_px == o.x_px && y_px == o.y_px &&
         theta_rad == o.theta_rad && x_um == o.x_um && y_um == o.y_um && sameValue(quality, o.quality) &&
         sameValue(residual_px, o.residual_px) && iterations == o.iterations && error == o.error &&
         sameValue(sigma_x_um, o.sigma_x_um) && sameValue(sigma_y_um, o.sigma_y_um) &&
         sameValue(sigma_theta_rad, o.sigma_theta_rad) &&
         std::equal(cov_px.begin(), cov_px.end(), o.cov_px.begin(), [](double a, double b) { return sameValue(a, b); });
}

double predictorErrorRmsUm(const std::vector<TickRecord>& ticks) {
  double sum = 0;
  std::size_t n = 0;
  for (const TickRecord& t : ticks) {
    if (!std::isfinite(t.x.predictor_error_um) || !std::isfinite(t.y.predictor_error_um)) continue;
    sum += t.x.predictor_error_um * t.x.predictor_error_um + t.y.predictor_error_um * t.y.predictor_error_um;
    ++n;
  }
  return n ? std::sqrt(sum / static_cast<double>(n)) : kRunNotAvailable;
}

nlohmann::json toJson(const RunFileSummary& s) {
  nlohmann::json j;
  j["status"] = toString(s.status);
  j["samples"] = s.samples;
  j["frames"] = s.frames;
  j["start"] = s.start_utc;
  j["stop"] = s.stop_utc.empty() ? nlohmann::json() : nlohmann::json(s.stop_utc);
  j["path"] = s.path_name;
  j["protocol"] = s.protocol;
  j["uuid"] = s.uuid;
  j["kind"] = s.kind;
  j["file"] = s.file;
  j["reason"] = s.reason;
  j["targets"] = s.targets;
  j["events"] = s.events;
  j["schema"] = s.schema_version;
  return j;
}

}  // namespace mtp
