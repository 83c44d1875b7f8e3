#pragma once
// The synthetic camera of the simulated bench: at capture(t) it pulls the stage's true pose at t
// and the target visible on the simulated LCD at t, and renders the LCD through the camera model
// (optics/SyntheticCamera). Geometry (eq. 6.1): a stage displacement s (stage axes = LCD axes)
// moves the LCD point under the principal point by +s, so the camera sees x̄ = x_target − s; the θ
// axis turns the camera about the image point principal point + rotationAxisOffsetPx (Fig 4.2),
// from the camera's own rotation cameraThetaRad. Noise is seeded by (seed, exposure time): the
// same inputs give the identical frame. Thread: one capturing thread (render buffers are reused).

#include <functional>
#include <optional>

#include "mtp/hw/Camera.h"
#include "mtp/io/Setup.h"
#include "mtp/optics/SyntheticCamera.h"
#include "mtp/sim/SimulatedLcd.h"
#include "mtp/sim/SimulatedStage.h"
#include "mtp/target/LcdImage.h"

namespace mtp {

/// Synthetic camera looking at the simulated stage's LCD.
class SimulatedCamera final : public Camera {
 public:
  /// `camera` / `lcd`: the true optics and LCD (the truth's M⁻¹ and V applied by the bench).
  SimulatedCamera(const CameraModel& camera, const LcdGeometry& lcd, TargetPattern pattern,
                  const SimulationTruth& truth, const SimulatedStage& stage, const SimulatedLcd& display);
  /// The stage pose at an exposure time (ns, the bench's time base); any thread that captures.
  using PoseSource = std::function<Pose2(std::int64_t)>;
  /// A camera that sees the LCD where `poseAt` says the stage was (e.g. the encoder positions a
  /// StageLink device reported, for a stage that is not simulated in this process).
  SimulatedCamera(const CameraModel& camera, const LcdGeometry& lcd, TargetPattern pattern,
                  const SimulationTruth& truth, PoseSource poseAt, const SimulatedLcd& display);
  Result<CameraFrame> capture(std::int64_t exposureMidNs) override;
  std::string describe() const override { return "synthetic camera (simulated bench)"; }
  /// Where the camera looks for a stage pose (the CameraPose of the render), for tests and truth.
  CameraPose poseFor(const Pose2& stagePose) const;

 private:
  CameraModel cam_;
  LcdGeometry lcd_;
  SimulationTruth truth_;
  PoseSource poseAt_;
  const SimulatedLcd& display_;
  SyntheticCamera synth_;
  CameraPose home_;
  bool haveRaster_ = false;
  TargetPlacement rasterPlacement_;
  TargetLayout rasterLayout_;
  LcdImage raster_;
  std::uint64_t index_ = 0;
};

}  // namespace mtp
