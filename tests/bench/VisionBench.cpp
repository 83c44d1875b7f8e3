// Estimator speed on one core, 640×480 (issue 3): Method 1 and Method 2 against the floor of one
// cv::threshold pass over the same frame. Frames come from SyntheticCamera (default photometry).
#include <benchmark/benchmark.h>

#include <opencv2/imgproc.hpp>

#include "mtp/optics/SyntheticCamera.h"
#include "mtp/vision/CheckerEstimator.h"
#include "mtp/vision/CrosshairEstimator.h"

namespace {

cv::Mat renderFrame(mtp::TargetPattern pattern) {
  const mtp::CameraModel cam;
  mtp::RenderSettings rs;
  rs.psfSigmaPx = 0.9;
  mtp::SyntheticCamera camera(cam, rs);
  mtp::TargetShot shot;
  shot.layout.pattern = pattern;
  shot.placement = {1921, 512};
  shot.thetaRad = 0.31;
  shot.offsetUPx = 12.3;
  shot.offsetVPx = -7.6;
  auto f = camera.renderShot(mtp::LcdGeometry{}, shot, 11);
  return f.ok() ? f->gray : cv::Mat();
}

void BM_CrosshairEstimate640x480(benchmark::State& state) {
  const cv::Mat frame = renderFrame(mtp::TargetPattern::Crosshair);
  mtp::EstimatorConfig cfg;
  cfg.options.dissertationMethod = state.range(0) != 0;
  mtp::CrosshairEstimator est(cfg);
  for (auto _ : state) {
    auto r = est.estimate(frame);
    benchmark::DoNotOptimize(r);
    if (!r.ok()) state.SkipWithError(r.error().message.c_str());
  }
}
BENCHMARK(BM_CrosshairEstimate640x480)->Arg(0)->Arg(1)->ArgName("dissertation")->Unit(benchmark::kMicrosecond);

void BM_CheckerEstimate640x480(benchmark::State& state) {
  const cv::Mat frame = renderFrame(mtp::TargetPattern::Checker);
  mtp::EstimatorConfig cfg;
  cfg.layout.pattern = mtp::TargetPattern::Checker;
  cfg.options.method = mtp::EstimatorMethod::Checker;
  cfg.options.dissertationMethod = state.range(0) != 0;
  mtp::CheckerEstimator est(cfg);
  for (auto _ : state) {
    auto r = est.estimate(frame);
    benchmark::DoNotOptimize(r);
    if (!r.ok()) state.SkipWithError(r.error().message.c_str());
  }
}
BENCHMARK(BM_CheckerEstimate640x480)->Arg(0)->Arg(1)->ArgName("dissertation")->Unit(benchmark::kMicrosecond);

void BM_ThresholdPass640x480(benchmark::State& state) {
  const cv::Mat frame = renderFrame(mtp::TargetPattern::Crosshair);
  cv::Mat out;
  for (auto _ : state) {
    cv::threshold(frame, out, 40, 255, cv::THRESH_BINARY);
    benchmark::DoNotOptimize(out.data);
  }
}
BENCHMARK(BM_ThresholdPass640x480)->Unit(benchmark::kMicrosecond);

}  // namespace
