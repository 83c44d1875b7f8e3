#include "mtp/runtime/RunRecorder.h"

#include "mtp/io/ProfileCalibration.h"
#include "mtp/target/TargetRasterizer.h"

namespace mtp {

Result<std::unique_ptr<RunRecorder>> RunRecorder::open(const std::filesystem::path& path, const Setup& setup,
                                                       const RunConfig& cfg, const std::string& version,
                                                       const std::string& gitHash, nlohmann::json parameters,
                                                       bool overwrite) {
  RunProvenance prov;
  prov.program_version = version;
  prov.git_hash = gitHash;
  prov.kind = "trajectory";
  prov.protocol = toString(cfg.protocol);
  prov.path_name = cfg.path.name;
  prov.profile = toJson(setup);
  prov.calibration_ids = activeCalibrationIds(prov.profile);
  prov.parameters = parameters.is_object() ? std::move(parameters) : nlohmann::json::object();
  prov.simulated = true;
  auto w = RunFileWriter::open(path, prov, RunFileWriterOptions{0.05, overwrite});
  if (!w.ok()) return w.error();
  return std::unique_ptr<RunRecorder>(new RunRecorder(std::move(w).value(), setup));
}

TickRecord RunRecorder::toRecord(const TickSample& s, std::int64_t t0Ns) {
  TickRecord r;
  r.t_s = static_cast<double>(s.tNs - t0Ns) * 1e-9;
  const double d[2] = {s.desired.x, s.desired.y}, ref[2] = {s.reference.x, s.reference.y},
               mo[2] = {s.model.x, s.model.y}, me[2] = {s.measured.x, s.measured.y},
               co[2] = {s.correction.x, s.correction.y}, fb[2] = {s.feedback.x, s.feedback.y},
               tr[2] = {s.truth.x, s.truth.y};
  for (int a = 0; a < 2; ++a) {
    AxisTick& x = r.axis(a);
    x.desired_um = d[a];
    x.reference_um = ref[a];
    x.model_um = mo[a];
    x.measured_um = me[a];
    x.correction_um = co[a];
    x.feedback_um = fb[a];
    x.voltage_v = s.voltage[static_cast<std::size_t>(a)];
    x.encoder_um = s.encoder[static_cast<std::size_t>(a)];
    x.true_um = tr[a];
  }
  r.theta_measured_rad = s.measured.theta;
  r.theta_true_rad = s.truth.theta;
  r.quality = s.quality;
  return r;
}

FrameRecord RunRecorder::toRecord(const FrameSample& f, std::int64_t t0Ns) {
  FrameRecord r;
  r.t_s = static_cast<double>(f.exposureMidNs - t0Ns) * 1e-9;
  r.ready_t_s = static_cast<double>(f.readyNs - t0Ns) * 1e-9;
  r.ok = f.valid;
  r.x_um = f.measured.x;
  r.y_um = f.measured.y;
  r.theta_rad = f.measured.theta;
  r.quality = f.quality;
  if (!f.valid) r.error = f.parityError ? "parity_error" : "estimate_failed";
  return r;
}

void RunRecorder::onTick(const TickSample& t) {
  if (t0Ns_ < 0) t0Ns_ = t.tNs;
  const TickRecord rec = toRecord(t, t0Ns_);
  lastTS_ = rec.t_s;
  writer_->appendTick(rec);
  // Each fault once, at the tick it fired; the ticks after it show how the stage came to rest.
  for (int f = 0; f < kFaultCount && (t.faults & ~faults_) != 0; ++f) {
    const std::uint32_t bit = 1u << f;
    if ((t.faults & bit) == 0 || (faults_ & bit) != 0) continue;
    faults_ |= bit;
    writer_->appendEvent(rec.t_s, "fault", nlohmann::json{{"fault", toString(static_cast<Fault>(f))}}.dump());
  }
  if (t.target == lastTarget_) return;
  // The target shown on the LCD changed (Fig 6.12): a target record and its event.
  lastTarget_ = t.target;
  TargetRecord r;
  r.t_s = static_cast<double>(t.tNs - t0Ns_) * 1e-9;
  r.stripe_index = t.target.stripeIndex;
  r.row_index = t.target.rowIndex;
  const Eigen::Vector2d p = targetReferenceUm(lcd_, pattern_, t.target);
  r.x_um = p.x();
  r.y_um = p.y();
  r.fine_x_um = t.target.codeOffsetXUm;
  r.fine_y_um = t.target.codeOffsetYUm;
  writer_->appendTarget(r);
  writer_->appendEvent(r.t_s, "target_update",
                       nlohmann::json{{"stripe_index", r.stripe_index}, {"row_index", r.row_index}}.dump());
}

void RunRecorder::onFrame(const FrameSample& f) { writer_->appendFrame(toRecord(f, std::max<std::int64_t>(t0Ns_, 0))); }

void RunRecorder::onEvent(const std::string& kind, const std::string& text) {
  writer_->appendEvent(lastTS_, kind, text);
}

void RunRecorder::onTicksDropped(std::uint64_t count) {
  if (count == 0) return;
  dropped_ += count;
  writer_->appendEvent(lastTS_, "ticks_dropped", nlohmann::json{{"count", count}, {"total", dropped_}}.dump());
}

Status RunRecorder::finish(const RunSummary& summary, const nlohmann::json& summaryJson,
                           const std::string& stopReason) {
  RunStatus st = RunStatus::Aborted;
  std::string reason;
  for (Fault f : summary.faults) {
    if (!reason.empty()) reason += ',';
    reason += toString(f);
  }
  if (dropped_ > 0) {
    st = RunStatus::Failed;
    reason = "record incomplete: " + std::to_string(dropped_) + " control ticks dropped before recording" +
             (reason.empty() ? "" : "; faults: " + reason);
  } else if (summary.completed) {
    st = RunStatus::Success;
  } else if (!summary.faults.empty()) {
    st = RunStatus::Failed;
  } else if (!stopReason.empty() || summary.finalState == RunState::Stopped) {
    st = RunStatus::Stopped;
    reason = stopReason.empty() ? "stopped" : stopReason;
  }
  if (writer_->failed()) reason.clear();  // the run ended because of the write error: that is the reason
  writer_->appendEvent(summary.completionS, "info", summaryJson.dump());
  return writer_->finish(st, reason);
}

}  // namespace mtp
