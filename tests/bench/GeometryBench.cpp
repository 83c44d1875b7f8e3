// Benchmarks of the geometry helpers (the camera map runs for every rendered sample).
#include <benchmark/benchmark.h>

#include "mtp/optics/CameraModel.h"

static void BM_LcdToImage(benchmark::State& state) {
  const mtp::CameraModel cam;
  const mtp::CameraPose pose{0.3, 1000.0, 2000.0};
  Eigen::Vector2d p(1234.5, 2345.6);
  for (auto _ : state) {
    p = mtp::lcdToImage(cam, pose, p) * 1e-9 + Eigen::Vector2d(1234.5, 2345.6);
    benchmark::DoNotOptimize(p);
  }
}
BENCHMARK(BM_LcdToImage);
