// Synthetic camera speed: the simulated camera renders ~60 frames per simulated second.
#include <benchmark/benchmark.h>

#include "mtp/optics/SyntheticCamera.h"
#include "mtp/target/TargetRasterizer.h"

namespace {

void renderBench(benchmark::State& state, mtp::TargetPattern pattern, double theta) {
  const mtp::CameraModel cam;  // 640×480, 5.6 µm, M⁻¹ = 7.6641
  mtp::RenderSettings rs;
  rs.supersample = 4;
  mtp::SyntheticCamera camera(cam, rs);
  const mtp::LcdGeometry lcd;
  mtp::TargetLayout layout;
  layout.pattern = pattern;
  if (pattern == mtp::TargetPattern::Checker) layout.referenceElements.clear();
  const auto image = mtp::rasterizeTarget(lcd, layout, {1920, 512});
  const mtp::CameraPose pose =
      mtp::poseMapping(cam, theta, {image->refXUm, image->refYUm}, cam.principalPoint() + Eigen::Vector2d(12.3, -7.7));
  std::uint64_t seed = 1;
  for (auto _ : state) {
    auto frame = camera.render(*image, pose, seed++);
    benchmark::DoNotOptimize(frame->gray.data);
  }
}

}  // namespace

/// 640×480 cross-hairs with dots, 4×4 supersampling, full noise model (issue 2 item 4: ≤ 20 ms).
static void BM_RenderFrame640x480(benchmark::State& state) { renderBench(state, mtp::TargetPattern::Crosshair, 0.3); }
BENCHMARK(BM_RenderFrame640x480)->Unit(benchmark::kMillisecond);

/// Dense case: the checker lights half the field of view, every pixel is integrated.
static void BM_RenderFrame640x480Checker(benchmark::State& state) {
  renderBench(state, mtp::TargetPattern::Checker, 0.3);
}
BENCHMARK(BM_RenderFrame640x480Checker)->Unit(benchmark::kMillisecond);
