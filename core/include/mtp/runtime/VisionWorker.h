#pragma once
// The vision role's worker (Fig 6.11): one frame job (the exposure time) → one measurement x̄
// (target relative to the principal point, LCD axes, eq. 6.1), by one of
//   ideal  – the exact x̄ of the bench's model sensor (simulation only);
//   model  – that x̄ plus Gaussian noise of the estimator's size (seeded per frame);
//   render – a frame from the bench's camera (the simulated camera renders the LCD from the
//            stage's pose at the exposure; a hardware camera stamps its own exposure time) →
//            CrosshairEstimator (+ OffsetCodeReader for digital code).
// For digital code the decoded offset is subtracted (eq. 6.3): the loop sees x̄ − x_offset.
// The worker never sees the truth: the model sensor is a simulated device of the bench.
// Thread: one instance per vision thread; process() is deterministic in (job, seed, bench).

#include <cstdint>
#include <memory>
#include <string>

#include "mtp/io/Setup.h"
#include "mtp/runtime/FrameSample.h"
#include "mtp/runtime/LiveFrame.h"
#include "mtp/runtime/RunConfig.h"

namespace mtp {

class Camera;
class ModelSensor;

/// Work item handed from the control thread to the vision role.
struct FrameJob {
  std::int64_t exposureMidNs = 0;  ///< requested mid-exposure time
  std::uint64_t index = 0;
  double runTimeS = 0;  ///< exposure time since the start of the run
  bool operator==(const FrameJob&) const = default;
};

/// Turns frame jobs into measurements.
class VisionWorker {
 public:
  /// `camera`: render vision's camera; `sensor`: ideal / model vision's sensor. Not owned; the one
  /// the mode needs must outlive the worker (a missing one makes every frame invalid).
  VisionWorker(const Setup& setup, const RunConfig& config, Camera* camera, const ModelSensor* sensor);
  ~VisionWorker();
  VisionWorker(VisionWorker&&) noexcept;

  /// Processes one job; `readyNs` is left to the caller (exposure + latency). With `view`, the
  /// frame, the estimator's overlay and the result are also written there (render mode; costs the
  /// overlay bookkeeping, so pass it only for frames that will be shown).
  FrameSample process(const FrameJob& job, LiveFrame* view = nullptr);
  /// Description of the camera frames come from ("" for ideal / model vision).
  std::string cameraDescription() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mtp
