#include "mtp/runtime/VisionWorker.h"

#include <random>

#include "mtp/hw/SimulatedCamera.h"
#include "mtp/target/TargetRasterizer.h"
#include "mtp/vision/CrosshairEstimator.h"
#include "mtp/vision/OffsetCodeReader.h"

namespace mtp {

struct VisionWorker::Impl {
  Setup setup;
  RunConfig config;
  TargetLayout layout;
  Eigen::Vector2d ref0;  // LCD point under the principal point at the start (the start target)
  std::unique_ptr<SimulatedCamera> camera;
  std::unique_ptr<Camera> hardware;  // replaces `camera` when set
  std::unique_ptr<CrosshairEstimator> estimator;
  std::unique_ptr<OffsetCodeReader> reader;
};

VisionWorker::VisionWorker(const Setup& setup, const RunConfig& config, const TargetPlacement& start)
    : impl_(std::make_unique<Impl>()) {
  impl_->setup = setup;
  impl_->config = config;
  impl_->layout = setup.target;
  impl_->layout.offsetCode.enabled = config.protocol == CommandProtocol::DigitalCode;
  impl_->ref0 = targetReferenceUm(setup.lcd, setup.target.pattern, start);
  if (config.vision == VisionMode::Render) {
    impl_->camera =
        std::make_unique<SimulatedCamera>(setup.camera, setup.lcd, impl_->layout, RenderSettings{}, config.seed);
    impl_->estimator =
        std::make_unique<CrosshairEstimator>(EstimatorConfig{setup.camera, setup.lcd, impl_->layout, {}});
    impl_->reader = std::make_unique<OffsetCodeReader>(setup.camera, setup.lcd, impl_->layout.offsetCode);
  }
}

VisionWorker::~VisionWorker() = default;
VisionWorker::VisionWorker(VisionWorker&&) noexcept = default;

void VisionWorker::setCamera(std::unique_ptr<Camera> camera) { impl_->hardware = std::move(camera); }

std::string VisionWorker::cameraDescription() const {
  if (impl_->hardware) return impl_->hardware->describe();
  return impl_->camera ? impl_->camera->describe() : std::string();
}

FrameSample VisionWorker::process(const FrameJob& job, LiveFrame* view) {
  Impl& m = *impl_;
  FrameSample f;
  f.exposureMidNs = job.exposureMidNs;
  f.target = job.shown.placement;
  if (m.config.visionFailAfterS > 0 && job.runTimeS >= m.config.visionFailAfterS) return f;     // injected loss
  const Eigen::Vector2d trueBar = job.targetLcdUm - Eigen::Vector2d(job.truth.x, job.truth.y);  // eq. 6.1
  switch (m.config.vision) {
    case VisionMode::Ideal:
      f.measured = {trueBar.x() - job.offsetUm.x(), trueBar.y() - job.offsetUm.y(), job.truth.theta};
      f.valid = true;
      f.quality = 1;
      break;
    case VisionMode::Model: {
      std::mt19937_64 rng(m.config.seed * 0x9E3779B97F4A7C15ull + job.index * 0xBF58476D1CE4E5B9ull + 1);
      std::normal_distribution<double> n(0.0, 1.0);
      f.measured = {trueBar.x() - job.offsetUm.x() + m.config.modelNoiseUm * n(rng),
                    trueBar.y() - job.offsetUm.y() + m.config.modelNoiseUm * n(rng),
                    job.truth.theta + m.config.modelNoiseRad * n(rng)};
      f.valid = true;
      f.quality = 1;
      if (m.config.protocol == CommandProtocol::DigitalCode) {
        f.codeX = job.shown.codeX;
        f.codeY = job.shown.codeY;
      }
      break;
    }
    case VisionMode::Render: {
      Result<CameraFrame> frame = Error{"camera_none", "no camera"};
      if (m.hardware) {
        frame = m.hardware->capture(job.exposureMidNs);
        if (frame.ok()) f.exposureMidNs = frame->exposureMidNs;
      } else {
        // LCD point under the principal point: start point + stage displacement (sign of eq. 6.1).
        const CameraPose pose{job.truth.theta, m.ref0.x() + job.truth.x, m.ref0.y() + job.truth.y};
        const Status s = m.camera->setScene(job.shown.placement, pose);
        if (!s.ok()) {
          if (view) view->error = s.error().message;
          break;
        }
        frame = m.camera->capture(job.exposureMidNs);
        if (view) view->truth = job.truth;
      }
      if (!frame.ok()) {
        if (view) view->error = frame.error().message;
        break;
      }
      // The synthetic camera renders a new Mat per frame (shared); a device's buffer may be reused: copy.
      if (view) view->gray = m.hardware ? frame->gray.clone() : frame->gray;
      auto est = m.estimator->estimate(frame->gray, view ? &view->overlay : nullptr);
      if (!est.ok()) {
        if (view) view->error = "estimator: " + est.error().message;
        break;
      }
      if (view) {
        view->estimated = true;
        view->estimate = *est;
      }
      f.quality = est->quality.converged ? 1.0 : 0.5;
      Eigen::Vector2d offset(0, 0);
      if (m.config.protocol == CommandProtocol::DigitalCode) {
        auto code = m.reader->read(frame->gray, *est);
        if (!code.ok()) {
          f.parityError = code.error().code.rfind("parity", 0) == 0 || code.error().code == "invalid_symbol";
          if (view) view->error = "offset code: " + code.error().message;
          break;
        }
        f.codeX = code->xCode;
        f.codeY = code->yCode;
        offset = {code->xUm, code->yUm};
      }
      f.measured = {est->xUm - offset.x(), est->yUm - offset.y(), wrapPi(est->thetaRad)};
      f.valid = true;
      break;
    }
  }
  if (view) {
    view->sample = f;
    view->jobIndex = job.index;
    view->source = m.hardware ? m.hardware->describe() : (m.camera ? m.camera->describe() : std::string());
  }
  return f;
}

}  // namespace mtp
