#pragma once
// The vision role (Fig 6.11): one frame job (exposure time, true stage pose, target on the LCD) →
// one measurement x̄ (target relative to the principal point, LCD axes, eq. 6.1), by one of
//   ideal  – the exact x̄;
//   model  – x̄ plus Gaussian noise of the estimator's size (seeded per frame);
//   render – synthetic camera frame + CrosshairEstimator (+ OffsetCodeReader for digital code);
//            with a hardware camera set (setCamera), the frame is captured from it instead and the
//            job's truth is ignored (the estimate is what the camera sees).
// Simulation geometry (eq. 6.1 sign convention): a stage displacement s (stage axes = LCD axes)
// moves the LCD point under the principal point by +s, so x̄ = x_target − s. For digital code the
// decoded offset is subtracted (eq. 6.3): the loop sees x̄ − x_offset.
// Thread: one instance per vision thread; process() is deterministic in (job, seed).

#include <cstdint>
#include <memory>
#include <string>

#include "mtp/geometry/Pose2.h"
#include "mtp/hw/TargetState.h"
#include "mtp/io/Setup.h"
#include "mtp/runtime/FrameSample.h"
#include "mtp/runtime/LiveFrame.h"
#include "mtp/runtime/RunConfig.h"

namespace mtp {

class Camera;

/// Work item handed from the control thread to the vision role.
struct FrameJob {
  std::int64_t exposureMidNs = 0;
  std::uint64_t index = 0;
  double runTimeS = 0;                    ///< exposure time since the start of the run
  Pose2 truth;                            ///< true stage pose at exposure (stage axes, from the start)
  TargetState shown;                      ///< target on the LCD at exposure
  Eigen::Vector2d targetLcdUm{0, 0};      ///< target displacement from the start target, LCD µm
  Eigen::Vector2d offsetUm{0, 0};         ///< code offset drawn (digital code), LCD µm
  Eigen::Vector2d shiftAtExposure{0, 0};  ///< cumulative (target − offset) shift at exposure
};

/// Turns frame jobs into measurements.
class VisionWorker {
 public:
  VisionWorker(const Setup& setup, const RunConfig& config, const TargetPlacement& startPlacement);
  ~VisionWorker();
  VisionWorker(VisionWorker&&) noexcept;

  /// Processes one job; `readyNs` is left to the caller (exposure + latency). With `view`, the
  /// frame, the estimator's overlay and the result are also written there (render mode; costs the
  /// overlay bookkeeping, so pass it only for frames that will be shown).
  FrameSample process(const FrameJob& job, LiveFrame* view = nullptr);
  /// Captures from `camera` instead of the synthetic camera (render mode only; owned from now on).
  /// Frames are stamped with the camera's own mid-exposure time.
  void setCamera(std::unique_ptr<Camera> camera);
  /// Description of the camera frames come from ("" for ideal / model vision).
  std::string cameraDescription() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mtp
