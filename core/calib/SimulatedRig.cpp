#include "mtp/calib/SimulatedRig.h"

#include <cmath>
#include <optional>

#include "mtp/geometry/Pose2.h"
#include "mtp/optics/SyntheticCamera.h"
#include "mtp/target/TargetRasterizer.h"

namespace mtp {

/// StageDriver over the plant: voltages held for one control period, advance() steps the plant.
class SimulatedRig::Stage final : public StageDriver {
 public:
  explicit Stage(const XYThetaStageParams& p) : plant_(p) {}
  Status drive(const std::array<double, 3>& v) override {
    for (double x : v)
      if (!std::isfinite(x)) return Status::fail("bad_drive", "drive voltage is not finite");
    volts_ = v;
    return Ok{};
  }
  StageReadout read() const override {
    const Pose2 e = plant_.encoderPose();
    return StageReadout{{e.x, e.y, e.theta}, false};
  }
  void stop() override { volts_ = {0, 0, 0}; }
  void advance(double /*dtS*/) override { plant_.step({volts_[0], volts_[1], volts_[2]}); }
  Pose2 truePose() const override { return plant_.truePose(); }
  std::string describe() const override { return "simulated XYθ stage"; }
  XYThetaStage plant_;
  std::array<double, 3> volts_{0, 0, 0};
};

/// Target sink: remembers what is shown (the camera renders it) and the layout.
class SimulatedRig::Sink final : public TargetSink {
 public:
  explicit Sink(TargetLayout layout) : layout_(std::move(layout)) {}
  std::int64_t show(const TargetState& state) override {
    if (!(state.placement == state_.placement) || !shown_) dirty_ = true;
    state_ = state;
    shown_ = true;
    return state.shownNs;
  }
  void setLayout(const TargetLayout& layout) {
    if (!(layout == layout_)) dirty_ = true;
    layout_ = layout;
  }
  bool shown_ = false;
  bool dirty_ = true;
  TargetState state_;
  TargetLayout layout_;
};

/// Synthetic camera looking at the LCD on the simulated stage through the rotary mount.
class SimulatedRig::Camera final : public mtp::Camera {
 public:
  Camera(const Setup& setup, const SimulationTruth& truth, const Stage& stage, Sink& sink, double invM, double pitchV)
      : setup_(setup), truth_(truth), stage_(stage), sink_(sink) {
    cam_ = setup.camera;
    cam_.invMagnification = invM;
    lcd_ = setup.lcd;
    lcd_.pitchVUm = pitchV;
    synth_.emplace(cam_, truth.render);
    TargetPlacement centre;
    centre.stripeIndex = 3 * (lcd_.columns / 2) + 1;
    centre.rowIndex = lcd_.rows / 2;
    const Eigen::Vector2d ref = targetReferenceUm(lcd_, setup.target.pattern, centre);
    home_ = poseMapping(cam_, truth.cameraThetaRad, ref, cam_.principalPoint() + truth.targetOffsetPx);
  }

  Result<CameraFrame> capture(std::int64_t exposureMidNs) override {
    if (!sink_.shown_) return Result<CameraFrame>::fail("camera_no_target", "nothing is shown on the simulated LCD");
    if (sink_.dirty_) {
      auto img = rasterizeTarget(lcd_, sink_.layout_, sink_.state_.placement);
      if (!img) return img.error();
      image_ = std::move(*img);
      sink_.dirty_ = false;
    }
    const Pose2 p = stage_.truePose();
    // LCD moves with the stage: the LCD point under the principal point moves the other way.
    const double phi = stage_.plant_.axisTheta().position();  // camera mount angle, rad
    const double theta = truth_.cameraThetaRad + phi;
    Eigen::Vector2d t(home_.tXUm - p.x, home_.tYUm - p.y);
    // Rotation about image point A = c + axis offset: T' = T − s·R(−θ')·(A − c + R(φ)(c − A)).
    const Eigen::Vector2d c = cam_.principalPoint();
    const Eigen::Vector2d a = c + truth_.rotationAxisOffsetPx;
    const Eigen::Vector2d d = (a - c) + rotation(phi) * (c - a);
    t -= cam_.umPerPx() * (rotation(-theta) * d);
    const CameraPose pose{wrapPi(theta), t.x(), t.y()};
    const std::uint64_t seed = truth_.seed * 1000003ull + index_;
    auto r = synth_->render(image_, pose, seed);
    if (!r) return r.error();
    CameraFrame f;
    f.gray = r->gray;
    f.exposureMidNs = exposureMidNs;
    f.index = index_++;
    return f;
  }
  std::string describe() const override { return "simulated camera (synthetic render of the stage LCD)"; }

 private:
  const Setup& setup_;
  SimulationTruth truth_;
  const Stage& stage_;
  Sink& sink_;
  CameraModel cam_;
  LcdGeometry lcd_;
  std::optional<SyntheticCamera> synth_;
  CameraPose home_;
  LcdImage image_;
  std::uint64_t index_ = 0;
};

SimulatedRig::SimulatedRig(const Setup& setup, const SimulationTruth& truth) : setup_(setup), truth_(truth) {
  for (AxisPlantParams* a : {&params_.x, &params_.y}) {
    a->friction.enabled = truth.friction;
    a->friction.breakawayV = truth.breakawayV;
    a->friction.coulombV = truth.breakawayV * truth.coulombFraction;
  }
  stage_ = std::make_unique<Stage>(params_);
  sink_ = std::make_unique<Sink>(setup_.target);
  camera_ = std::make_unique<Camera>(setup_, truth_, *stage_, *sink_, trueInvMagnification(), truePitchVUm());
  rig_ = std::make_unique<CalibrationRig>(setup_, stage_.get(), camera_.get(), sink_.get(), RigPacing::Simulated,
                                          params_.x.dtS);
  rig_->setLayoutHook([this](const TargetLayout& l) -> Status {
    sink_->setLayout(l);
    return Ok{};
  });
}

SimulatedRig::~SimulatedRig() = default;

const XYThetaStage& SimulatedRig::plant() const { return stage_->plant_; }

double SimulatedRig::trueInvMagnification() const {
  return truth_.invMagnification > 0 ? truth_.invMagnification : setup_.camera.invMagnification;
}
double SimulatedRig::truePitchVUm() const { return truth_.pitchVUm > 0 ? truth_.pitchVUm : setup_.lcd.pitchVUm; }
Eigen::Vector2d SimulatedRig::trueRotationAxisPx() const {
  return setup_.camera.principalPoint() + truth_.rotationAxisOffsetPx;
}

}  // namespace mtp
