#include "mtp/hw/SimulatedCamera.h"

#include "mtp/target/TargetRasterizer.h"

namespace mtp {

SimulatedCamera::SimulatedCamera(const CameraModel& camera, const LcdGeometry& lcd, const TargetLayout& layout,
                                 const RenderSettings& settings, std::uint64_t seed)
    : cam_(camera, settings), lcd_(lcd), layout_(layout), seed_(seed) {}

Status SimulatedCamera::setScene(const TargetPlacement& placement, const CameraPose& pose) {
  if (!haveRaster_ || !(placement == rasterPlacement_)) {
    auto r = rasterizeTarget(lcd_, layout_, placement);
    if (!r.ok()) return r.error();
    raster_ = std::move(r).value();
    rasterPlacement_ = placement;
    haveRaster_ = true;
  }
  pose_ = pose;
  return Ok{};
}

Result<CameraFrame> SimulatedCamera::capture(std::int64_t exposureMidNs) {
  if (!haveRaster_) return Error{"camera_no_scene", "synthetic camera: no target shown yet"};
  const std::uint64_t s = seed_ * 0x9E3779B97F4A7C15ull ^ static_cast<std::uint64_t>(exposureMidNs);
  auto f = cam_.render(raster_, pose_, s);
  if (!f.ok()) return f.error();
  return CameraFrame{std::move(f->gray), exposureMidNs, index_++};
}

}  // namespace mtp
