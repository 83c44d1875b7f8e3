// Estimator speed on one core, 640×480 (issue 3): Method 1, Method 2 and the grid against the floor of one
// cv::threshold pass over the same frame. Frames come from SyntheticCamera (default photometry).
#include <benchmark/benchmark.h>

#include <opencv2/imgproc.hpp>

#include "mtp/optics/SyntheticCamera.h"
#include "mtp/vision/CheckerEstimator.h"
#include "mtp/vision/CrosshairEstimator.h"
#include "mtp/vision/GridEstimator.h"

namespace {

cv::Mat renderFrame(mtp::TargetPattern pattern, int width = 640, int height = 480) {
  mtp::CameraModel cam;
  cam.width = width;
  cam.height = height;
  mtp::RenderSettings rs;
  rs.psfSigmaPx = 0.9;
  if (pattern == mtp::TargetPattern::Grid) rs.gainDn = 300;  // the rows unclipped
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

// Method 1 ending on the band centroid (EstimatorOptions::modelProfile off; the default ends on
// the model-profile fit).
// Estimates the bench cross-hairs frame with `cfg` in the benchmark loop.
void estimateCrosshair(benchmark::State& state, const mtp::EstimatorConfig& cfg) {
  const cv::Mat frame = renderFrame(mtp::TargetPattern::Crosshair);
  mtp::CrosshairEstimator est(cfg);
  for (auto _ : state) {
    auto r = est.estimate(frame);
    benchmark::DoNotOptimize(r);
    if (!r.ok()) state.SkipWithError(r.error().message.c_str());
  }
}

void BM_CrosshairEstimateCentroid640x480(benchmark::State& state) {
  mtp::EstimatorConfig cfg;
  cfg.options.modelProfile = false;
  estimateCrosshair(state, cfg);
}
BENCHMARK(BM_CrosshairEstimateCentroid640x480)->Unit(benchmark::kMicrosecond);

// Method 1 with the matched line profile (EstimatorOptions::matchedProfile, opt-in).
void BM_CrosshairEstimateMatched640x480(benchmark::State& state) {
  mtp::EstimatorConfig cfg;
  cfg.options.matchedProfile = true;
  estimateCrosshair(state, cfg);
}
BENCHMARK(BM_CrosshairEstimateMatched640x480)->Unit(benchmark::kMicrosecond);

// Closed loop: ROI tracking from the previous frame's estimate (EstimatorOptions::trackRoi); the
// first, untimed call primes it. BM_CrosshairEstimate640x480 above is the cold single-frame time.
void BM_CrosshairEstimateTracked640x480(benchmark::State& state) {
  const cv::Mat frame = renderFrame(mtp::TargetPattern::Crosshair);
  mtp::EstimatorConfig cfg;
  cfg.options.trackRoi = true;
  mtp::CrosshairEstimator est(cfg);
  if (!est.estimate(frame).ok()) state.SkipWithError("priming estimate failed");
  for (auto _ : state) {
    auto r = est.estimate(frame);
    benchmark::DoNotOptimize(r);
    if (!r.ok()) state.SkipWithError(r.error().message.c_str());
  }
}
BENCHMARK(BM_CrosshairEstimateTracked640x480)->Unit(benchmark::kMicrosecond);

// Issue 3 bad input: an 8000×6000 (48 Mpx, under the 50 Mpx limit) cross-hairs frame must finish
// in bounded time. Same target and photometry, a camera with a wide field of view.
void BM_CrosshairEstimate8000x6000(benchmark::State& state) {
  const cv::Mat frame = renderFrame(mtp::TargetPattern::Crosshair, 8000, 6000);
  if (frame.empty()) state.SkipWithError("render failed");
  mtp::EstimatorConfig cfg;
  cfg.camera.width = 8000;
  cfg.camera.height = 6000;
  mtp::CrosshairEstimator est(cfg);
  for (auto _ : state) {
    auto r = est.estimate(frame);
    benchmark::DoNotOptimize(r);
    if (!r.ok()) state.SkipWithError(r.error().message.c_str());
  }
}
BENCHMARK(BM_CrosshairEstimate8000x6000)->Iterations(3)->Unit(benchmark::kMillisecond);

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

void BM_GridEstimate640x480(benchmark::State& state) {
  const cv::Mat frame = renderFrame(mtp::TargetPattern::Grid);
  mtp::EstimatorConfig cfg;
  cfg.layout.pattern = mtp::TargetPattern::Grid;
  cfg.options.method = mtp::EstimatorMethod::Grid;
  mtp::GridEstimator est(cfg);
  for (auto _ : state) {
    auto r = est.estimate(frame);
    benchmark::DoNotOptimize(r);
    if (!r.ok()) state.SkipWithError(r.error().message.c_str());
  }
}
BENCHMARK(BM_GridEstimate640x480)->Unit(benchmark::kMicrosecond);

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
