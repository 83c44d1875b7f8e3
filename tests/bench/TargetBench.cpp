// Rasterising a target on the full 1280×1024 LCD (the display thread does it per new target).
#include <benchmark/benchmark.h>

#include "mtp/target/TargetRasterizer.h"

static void BM_RasterizeCrosshair1280x1024(benchmark::State& state) {
  const mtp::LcdGeometry lcd;
  mtp::TargetLayout layout;
  layout.offsetCode.enabled = true;
  int s = 1000;
  for (auto _ : state) {
    auto img = mtp::rasterizeTarget(lcd, layout, {s++ % 3000 + 100, 500, 45.0, 120.0});
    benchmark::DoNotOptimize(img->rgb.data);
  }
}
BENCHMARK(BM_RasterizeCrosshair1280x1024)->Unit(benchmark::kMillisecond);
