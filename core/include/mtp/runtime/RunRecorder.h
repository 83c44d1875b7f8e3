#pragma once
// Records one closed-loop run into a run file (.mtprun, core/io RunFileWriter): every control tick,
// every frame and the closing status. The same recorder serves `mtp simulate --out` and GUI runs.
// Threads: onTick/onFrame may be called from any one thread (they only queue records; the writer's
// own thread commits at least every 100 ms); finish() once, after the last sample.
// Nothing lost silently: ticks the caller could not deliver (a full queue) are reported with
// onTicksDropped() and recorded as "ticks_dropped" events; a record with such a gap, or one whose
// writing failed (failed(): poll it and end the run), closes as failed with the reason.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

#include "mtp/base/Result.h"
#include "mtp/io/RunFileWriter.h"
#include "mtp/io/Setup.h"
#include "mtp/runtime/FrameSample.h"
#include "mtp/runtime/RunConfig.h"
#include "mtp/runtime/RunSummary.h"
#include "mtp/runtime/TickSample.h"

namespace mtp {

/// Maps runtime samples to run-file records; times are seconds from the first tick.
class RunRecorder {
 public:
  /// Opens `path` for a trajectory run of `cfg` with profile `setup`; `version`/`gitHash` are the
  /// program's. `parameters` lands in the provenance as given, plus "run_config": configJson(cfg)
  /// (the path's parameters, loop and estimator settings and the controller gains the run starts with). An existing
  /// file is replaced only with `overwrite` (errors of RunFileWriter::open). `kind` is the
  /// provenance's kind (the report the run gets: "trajectory", "iso230_2").
  static Result<std::unique_ptr<RunRecorder>> open(const std::filesystem::path& path, const Setup& setup,
                                                   const RunConfig& cfg, const std::string& version,
                                                   const std::string& gitHash, nlohmann::json parameters = {},
                                                   bool overwrite = false, const std::string& kind = "trajectory");

  /// The provenance of a simulated run of `cfg` with profile `setup`, of kind `kind` (the report
  /// it gets): profile, active calibrations, path, protocol, and `parameters` plus "run_config".
  static RunProvenance provenance(const Setup& setup, const RunConfig& cfg, const std::string& kind,
                                  const std::string& version, const std::string& gitHash, nlohmann::json parameters);

  void onTick(const TickSample& t);
  void onFrame(const FrameSample& f);
  /// Parameters known at the end only (a test's results): they replace the provenance's parameters
  /// at finish() (RunFileWriter::setFinalParameters). The thread of onTick().
  void setFinalParameters(nlohmann::json parameters) { writer_->setFinalParameters(std::move(parameters)); }
  /// An event ("estop", "parameter_change", "fault", …) at the time of the last tick.
  void onEvent(const std::string& kind, const std::string& text);
  /// `count` ticks after the last one delivered were lost before reaching the recorder: a
  /// "ticks_dropped" event {"count", "total"} at the last tick's time; the run closes as failed.
  void onTicksDropped(std::uint64_t count);
  /// Ticks reported lost so far.
  std::uint64_t ticksDropped() const { return dropped_; }
  /// True once writing the run file failed (any thread, cheap): end the run; finish() says why.
  bool failed() const { return writer_->failed(); }
  /// Closes the record. Status: failed when writing failed or ticks were dropped (the reason says
  /// which), success when the path completed, failed (reason = the faults) on a fault, stopped
  /// when the run was stopped (reason = `stopReason`, e.g. "SIGTERM"), aborted otherwise.
  /// `summaryJson` is stored as the closing "info" event, and summaryRecord(summary) as a
  /// "run_summary" event (the run statistics reports state). Returns the write error, if any.
  Status finish(const RunSummary& summary, const nlohmann::json& summaryJson, const std::string& stopReason = "");
  /// The run statistics as recorded in the "run_summary" event: max_dev_um, rms_dev_um,
  /// predictor_error_rms_um (null when the loop computed no ē), completion_s, completed, f_tp_hz,
  /// f_vb_hz, velocity_stops, ticks, missed_ticks, frames, state, faults, e_stopped. One definition
  /// for every reader (GUI status, reports, `mtp simulate`).
  static nlohmann::json summaryRecord(const RunSummary& summary, bool predictorErrorComputed);
  /// After finish(): the .mtprun alone holds the whole run (RunFileWriter::selfContained()).
  bool selfContained() const { return writer_->selfContained(); }
  const std::filesystem::path& path() const { return writer_->path(); }

  /// What a run was made with, for reports: {"path": {name, points, duration_s, length_um},
  /// "loop": {protocol, feedback, smith_predictor, control_hz, target_hz, settle_s,
  /// geometric_errors, seed}, "estimator": {vision, vision_hz, latency_s, threading,
  /// vision_threads, model_noise_um, model_noise_rad, camera}, "controller": controllerJson(),
  /// "predictor_model": {friction_threshold_v}}. Units in the key names.
  static nlohmann::json configJson(const RunConfig& cfg);
  /// Controller gains per axis {"x"|"y"|"theta": {kp, ti_s, td_s, deriv_filter_s,
  /// integral_reset_um, lead_s, lag_s, velocity_feedforward}, saturation_v, encoder_aided_model}
  /// (kp in V/µm for X/Y, V/rad for θ).
  static nlohmann::json controllerJson(const ControllerParams& c);
  /// The run-file record of tick `s` (t_s from `t0Ns`). The predictor error ē is copied only when
  /// `predictorErrorComputed` (the loop computes it on the simulated bench with vision feedback; its
  /// 0 otherwise means "not computed" and is recorded as NaN, not recorded).
  static TickRecord toRecord(const TickSample& s, std::int64_t t0Ns, bool predictorErrorComputed);
  /// The run-file record of frame `f` (times from `t0Ns`).
  static FrameRecord toRecord(const FrameSample& f, std::int64_t t0Ns);

 private:
  RunRecorder(std::unique_ptr<RunFileWriter> writer, const Setup& setup, bool predictorErrorComputed)
      : writer_(std::move(writer)),
        lcd_(setup.lcd),
        pattern_(setup.target.pattern),
        predictorErrorComputed_(predictorErrorComputed) {}
  std::unique_ptr<RunFileWriter> writer_;
  LcdGeometry lcd_;
  TargetPattern pattern_;
  bool predictorErrorComputed_ = false;  ///< vision feedback on the simulated bench (LoopStep)
  std::int64_t t0Ns_ = -1;
  double lastTS_ = 0;
  std::uint64_t dropped_ = 0;
  TargetPlacement lastTarget_{-1, -1};
  std::uint32_t faults_ = 0;  // TickSample::faults already recorded as "fault" events
};

}  // namespace mtp
