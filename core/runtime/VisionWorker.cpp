#include "mtp/runtime/VisionWorker.h"

#include <random>

#include "mtp/hw/Camera.h"
#include "mtp/sim/ModelSensor.h"
#include "mtp/target/TargetErrc.h"
#include "mtp/vision/OffsetCodeReader.h"
#include "mtp/vision/PoseEstimator.h"

namespace mtp {

struct VisionWorker::Impl {
  RunConfig config;
  int width = 0, height = 0;  // the profile's camera frame, px
  Camera* camera = nullptr;
  const ModelSensor* sensor = nullptr;
  std::unique_ptr<PoseEstimator> estimator;
  std::unique_ptr<OffsetCodeReader> reader;

  void render(const FrameJob& job, FrameSample& f, LiveFrame* view);
};

VisionWorker::VisionWorker(const Setup& setup, const RunConfig& config, Camera* camera, const ModelSensor* sensor)
    : impl_(std::make_unique<Impl>()) {
  impl_->config = config;
  impl_->width = setup.camera.width;
  impl_->height = setup.camera.height;
  impl_->camera = camera;
  impl_->sensor = sensor;
  if (config.vision == VisionMode::Render) {
    TargetLayout layout = setup.target;
    layout.offsetCode.enabled = config.protocol == CommandProtocol::DigitalCode;
    EstimatorConfig ec{setup.camera, setup.lcd, layout, {}};
    // The grid is read by its own estimator; every other target by the cross-hairs'.
    ec.options.method = layout.pattern == TargetPattern::Grid ? EstimatorMethod::Grid : EstimatorMethod::Crosshair;
    impl_->estimator = std::make_unique<PoseEstimator>(ec);
    impl_->reader = std::make_unique<OffsetCodeReader>(setup.camera, setup.lcd, layout.offsetCode);
  }
}

VisionWorker::~VisionWorker() = default;
VisionWorker::VisionWorker(VisionWorker&&) noexcept = default;

std::string VisionWorker::cameraDescription() const {
  return impl_->config.vision == VisionMode::Render && impl_->camera ? impl_->camera->describe() : std::string();
}

void VisionWorker::Impl::render(const FrameJob& job, FrameSample& f, LiveFrame* view) {
  if (!camera) {
    if (view) view->error = "no camera";
    return;
  }
  Result<CameraFrame> frame = camera->capture(job.exposureMidNs);
  if (!frame.ok()) {
    if (view) view->error = frame.error().message;
    return;
  }
  // The estimator's optics (principal point, pixel pitch) are the profile's camera: a frame of
  // another size (a camera's ROI or binning) would be measured against the wrong centre.
  if (frame->gray.cols != width || frame->gray.rows != height) {
    if (view) {
      view->error = "camera '" + camera->describe() + "' delivers " + std::to_string(frame->gray.cols) + " x " +
                    std::to_string(frame->gray.rows) + " px frames; the profile's camera is " + std::to_string(width) +
                    " x " + std::to_string(height) + " px (camera.width, camera.height): frame refused";
    }
    return;
  }
  f.exposureMidNs = frame->exposureMidNs;  // a hardware camera stamps its own exposure
  f.exposureHalfWindowNs = frame->exposureHalfWindowNs;
  // A device's buffer may be reused by the next capture: the view keeps its own copy.
  if (view) view->gray = frame->gray.clone();
  auto est = estimator->estimate(frame->gray, view ? &view->overlay : nullptr);
  if (!est.ok()) {
    if (view) view->error = "estimator: " + est.error().message;
    return;
  }
  if (view) {
    view->estimated = true;
    view->estimate = *est;
  }
  f.quality = est->quality.converged ? 1.0 : 0.5;
  Eigen::Vector2d offset(0, 0);
  if (config.protocol == CommandProtocol::DigitalCode) {
    auto code = reader->read(frame->gray, *est);
    if (!code.ok()) {
      f.parityError = code.error().code == TargetErrc::ParityErrorX || code.error().code == TargetErrc::ParityErrorY ||
                      code.error().code == TargetErrc::InvalidSymbol;
      if (view) view->error = "offset code: " + code.error().message;
      return;
    }
    f.codeX = code->xCode;
    f.codeY = code->yCode;
    offset = {code->xUm, code->yUm};
  }
  f.measured = {est->xUm - offset.x(), est->yUm - offset.y(), wrapPi(est->thetaRad)};
  f.sigmaXUm = est->sigmaXUm;
  f.sigmaYUm = est->sigmaYUm;
  f.sigmaThetaRad = est->sigmaThetaRad;
  f.valid = true;
}

FrameSample VisionWorker::process(const FrameJob& job, LiveFrame* view) {
  Impl& m = *impl_;
  FrameSample f;
  f.exposureMidNs = job.exposureMidNs;
  if (m.config.visionFailAfterS > 0 && job.runTimeS >= m.config.visionFailAfterS) return f;  // injected loss
  if (m.config.vision == VisionMode::Render) {
    m.render(job, f, view);
  } else if (m.sensor) {
    const std::optional<ModelMeasurement> exact = m.sensor->measure(job.exposureMidNs);
    if (exact) {
      f.target = exact->shown.placement;
      f.measured = exact->xBar;
      if (m.config.vision == VisionMode::Model) {
        std::mt19937_64 rng(m.config.seed * 0x9E3779B97F4A7C15ull + job.index * 0xBF58476D1CE4E5B9ull + 1);
        std::normal_distribution<double> n(0.0, 1.0);
        f.measured.x += m.config.modelNoiseUm * n(rng);
        f.measured.y += m.config.modelNoiseUm * n(rng);
        f.measured.theta += m.config.modelNoiseRad * n(rng);
        if (m.config.protocol == CommandProtocol::DigitalCode) {
          f.codeX = exact->shown.codeX;
          f.codeY = exact->shown.codeY;
        }
      }
      f.valid = true;
      f.quality = 1;
    }
  }
  if (view) {
    view->sample = f;
    view->jobIndex = job.index;
    view->source = m.camera ? m.camera->describe() : std::string();
  }
  return f;
}

}  // namespace mtp
