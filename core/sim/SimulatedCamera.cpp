#include "mtp/sim/SimulatedCamera.h"

#include "mtp/sim/SimErrc.h"
#include "mtp/target/TargetRasterizer.h"

namespace mtp {

SimulatedCamera::SimulatedCamera(const CameraModel& camera, const LcdGeometry& lcd, TargetPattern pattern,
                                 const SimulationTruth& truth, const SimulatedStage& stage, const SimulatedLcd& display)
    : SimulatedCamera(
          camera, lcd, pattern, truth, [&stage](std::int64_t t) { return stage.truePoseAt(t); }, display) {}

SimulatedCamera::SimulatedCamera(const CameraModel& camera, const LcdGeometry& lcd, TargetPattern pattern,
                                 const SimulationTruth& truth, PoseSource poseAt, const SimulatedLcd& display)
    : cam_(camera),
      lcd_(lcd),
      truth_(truth),
      poseAt_(std::move(poseAt)),
      display_(display),
      synth_(camera, truth.render) {
  TargetPlacement centre;
  centre.stripeIndex = 3 * (lcd_.columns / 2) + 1;
  centre.rowIndex = lcd_.rows / 2;
  const Eigen::Vector2d ref = targetReferenceUm(lcd_, pattern, centre);
  home_ = poseMapping(cam_, truth.cameraThetaRad, ref, cam_.principalPoint() + truth.targetOffsetPx);
}

CameraPose SimulatedCamera::poseFor(const Pose2& p) const {
  // Eq. 6.1: the LCD point under the principal point moves with the stage displacement.
  const double phi = p.theta;  // θ axis: the rotary camera mount, rad
  const double theta = truth_.cameraThetaRad + phi;
  Eigen::Vector2d t(home_.tXUm + p.x, home_.tYUm + p.y);
  // Rotation about image point A = c + axis offset: T' = T − s·R(−θ')·(A − c + R(φ)(c − A)).
  const Eigen::Vector2d c = cam_.principalPoint();
  const Eigen::Vector2d a = c + truth_.rotationAxisOffsetPx;
  const Eigen::Vector2d d = (a - c) + rotation(phi) * (c - a);
  t -= cam_.umPerPx() * (rotation(-theta) * d);
  return CameraPose{wrapPi(theta), t.x(), t.y()};
}

Result<CameraFrame> SimulatedCamera::capture(std::int64_t exposureMidNs) {
  const std::optional<TargetState> shown = display_.stateAt(exposureMidNs);
  if (!shown) return Result<CameraFrame>::fail(SimErrc::CameraNoTarget, "nothing is shown on the simulated LCD");
  const TargetLayout layout = display_.layout();
  if (!haveRaster_ || !(shown->placement == rasterPlacement_) || !(layout == rasterLayout_)) {
    auto img = rasterizeTarget(lcd_, layout, shown->placement);
    if (!img) return img.error();
    raster_ = std::move(*img);
    rasterPlacement_ = shown->placement;
    rasterLayout_ = layout;
    haveRaster_ = true;
  }
  const CameraPose pose = poseFor(poseAt_(exposureMidNs));
  const std::uint64_t seed = truth_.seed * 0x9E3779B97F4A7C15ull ^ static_cast<std::uint64_t>(exposureMidNs);
  auto r = synth_.render(raster_, pose, seed);
  if (!r) return r.error();
  return CameraFrame{std::move(r->gray), exposureMidNs, index_++};
}

}  // namespace mtp
