#include "mtp/runtime/RunRecorder.h"

#include <cmath>

#include "mtp/io/ProfileCalibration.h"
#include "mtp/target/TargetRasterizer.h"

namespace mtp {
namespace {

nlohmann::json gainsJson(const AxisGains& g) {
  return {{"kp", g.kp},
          {"ti_s", g.tiS},
          {"td_s", g.tdS},
          {"deriv_filter_s", g.derivFilterS},
          {"integral_reset_um", g.integralResetUm},
          {"lead_s", g.leadS},
          {"lag_s", g.lagS},
          {"velocity_feedforward", g.velocityFeedforward}};
}

}  // namespace

nlohmann::json RunRecorder::controllerJson(const ControllerParams& c) {
  return {{"x", gainsJson(c.x)},
          {"y", gainsJson(c.y)},
          {"theta", gainsJson(c.theta)},
          {"saturation_v", c.saturationV},
          {"encoder_aided_model", c.encoderAidedModel}};
}

nlohmann::json RunRecorder::configJson(const RunConfig& cfg) {
  return {{"path",
           {{"name", cfg.path.name},
            {"points", cfg.path.points.size()},
            {"duration_s", cfg.path.durationS()},
            {"length_um", cfg.path.lengthUm()}}},
          {"loop",
           {{"protocol", toString(cfg.protocol)},
            {"feedback", toString(cfg.feedback)},
            {"smith_predictor", cfg.predictor},
            {"control_hz", cfg.controlHz},
            {"target_hz", cfg.targetHz},
            {"settle_s", cfg.settleS},
            {"geometric_errors", cfg.geometricErrors},
            {"seed", cfg.seed}}},
          {"estimator",
           {{"vision", toString(cfg.vision)},
            {"vision_hz", cfg.visionHz},
            {"latency_s", cfg.latencyS},
            {"threading", cfg.threading == VisionThreading::SingleLifo ? "single_lifo" : "pool_fifo"},
            {"vision_threads", cfg.visionThreads},
            {"model_noise_um", cfg.modelNoiseUm},
            {"model_noise_rad", cfg.modelNoiseRad},
            {"camera", cfg.cameraSource.empty() ? std::string("synthetic") : cfg.cameraSource}}},
          {"controller", controllerJson(cfg.controller)},
          {"predictor_model", {{"friction_threshold_v", cfg.model.frictionThresholdV}}}};
}

RunProvenance RunRecorder::provenance(const Setup& setup, const RunConfig& cfg, const std::string& kind,
                                      const std::string& version, const std::string& gitHash,
                                      nlohmann::json parameters) {
  RunProvenance prov;
  prov.program_version = version;
  prov.git_hash = gitHash;
  prov.kind = kind;
  prov.protocol = toString(cfg.protocol);
  prov.path_name = cfg.path.name;
  prov.profile = toJson(setup);
  prov.calibration_ids = activeCalibrationIds(prov.profile);
  prov.parameters = parameters.is_object() ? std::move(parameters) : nlohmann::json::object();
  if (!prov.parameters.contains("run_config")) prov.parameters["run_config"] = configJson(cfg);
  prov.simulated = true;
  return prov;
}

Result<std::unique_ptr<RunRecorder>> RunRecorder::open(const std::filesystem::path& path, const Setup& setup,
                                                       const RunConfig& cfg, const std::string& version,
                                                       const std::string& gitHash, nlohmann::json parameters,
                                                       bool overwrite, const std::string& kind) {
  const RunProvenance prov = provenance(setup, cfg, kind, version, gitHash, std::move(parameters));
  auto w = RunFileWriter::open(path, prov, RunFileWriterOptions{0.05, overwrite});
  if (!w.ok()) return w.error();
  return std::unique_ptr<RunRecorder>(
      new RunRecorder(std::move(w).value(), setup, cfg.feedback == FeedbackSource::Vision));
}

TickRecord RunRecorder::toRecord(const TickSample& s, std::int64_t t0Ns, bool predictorErrorComputed) {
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
    x.predictor_error_um = predictorErrorComputed ? s.predictorErrorUm[static_cast<std::size_t>(a)] : kRunNotAvailable;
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
  if (f.valid && f.sigmaXUm > 0 && f.sigmaYUm > 0 && f.sigmaThetaRad > 0) {
    r.sigma_x_um = f.sigmaXUm;
    r.sigma_y_um = f.sigmaYUm;
    r.sigma_theta_rad = f.sigmaThetaRad;
  }
  if (!f.valid)
    r.error = f.parityError             ? "parity_error"
              : f.straddlesTargetChange ? "target_change_in_exposure"
                                        : "estimate_failed";
  return r;
}

void RunRecorder::onTick(const TickSample& t) {
  if (t0Ns_ < 0) t0Ns_ = t.tNs;
  const TickRecord rec = toRecord(t, t0Ns_, predictorErrorComputed_);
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

nlohmann::json RunRecorder::summaryRecord(const RunSummary& s, bool predictorErrorComputed) {
  nlohmann::json faults = nlohmann::json::array();
  for (Fault f : s.faults) faults.push_back(toString(f));
  return {{"max_dev_um", s.maxDevUm},
          {"rms_dev_um", s.rmsDevUm},
          {"settle_dev_um", s.settleDevUm},
          {"predictor_error_rms_um", predictorErrorComputed && std::isfinite(s.predictorErrorRmsUm)
                                         ? nlohmann::json(s.predictorErrorRmsUm)
                                         : nlohmann::json()},
          {"completion_s", s.completionS},
          {"completed", s.completed},
          {"f_tp_hz", s.fTpHz},
          {"f_vb_hz", s.fVbHz},
          {"velocity_stops", s.velocityStops},
          {"ticks", s.ticks},
          {"missed_ticks", s.missedTicks},
          {"frames", s.frames},
          {"state", toString(s.finalState)},
          {"faults", faults},
          {"e_stopped", s.eStopped}};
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
  writer_->appendEvent(summary.completionS, "run_summary", summaryRecord(summary, predictorErrorComputed_).dump());
  return writer_->finish(st, reason);
}

}  // namespace mtp
