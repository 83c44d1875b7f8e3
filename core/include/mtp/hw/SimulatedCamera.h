#pragma once
// Camera over the synthetic camera (optics/SyntheticCamera): looks at the simulated stage's LCD
// showing the host's target. The scene (target on the LCD and the camera extrinsics derived from the
// true stage pose) is set before each capture; the LCD raster is cached per target.
// Frame noise is seeded by (seed, exposure time): same inputs → identical frame.

#include <memory>

#include "mtp/hw/Camera.h"
#include "mtp/optics/SyntheticCamera.h"
#include "mtp/target/LcdGeometry.h"
#include "mtp/target/TargetLayout.h"

namespace mtp {

/// Synthetic camera looking at the simulated LCD.
class SimulatedCamera final : public Camera {
 public:
  SimulatedCamera(const CameraModel& camera, const LcdGeometry& lcd, const TargetLayout& layout,
                  const RenderSettings& settings, std::uint64_t seed);

  /// What the next capture sees: the target placement (incl. code offset) and the extrinsics.
  Status setScene(const TargetPlacement& placement, const CameraPose& pose);
  Result<CameraFrame> capture(std::int64_t exposureMidNs) override;
  std::string describe() const override { return "synthetic camera"; }

 private:
  SyntheticCamera cam_;
  LcdGeometry lcd_;
  TargetLayout layout_;
  std::uint64_t seed_;
  bool haveRaster_ = false;
  TargetPlacement rasterPlacement_;
  LcdImage raster_;
  CameraPose pose_;
  std::uint64_t index_ = 0;
};

}  // namespace mtp
