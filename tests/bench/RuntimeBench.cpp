// Runtime benchmarks: virtual-clock closed loop (speed vs. real time) and one rendered vision frame.
#include <benchmark/benchmark.h>

#include "mtp/command/PathGenerators.h"
#include "mtp/runtime/LoopCore.h"
#include "mtp/runtime/Simulation.h"
#include "mtp/runtime/VisionWorker.h"

namespace {

mtp::RunConfig benchConfig(mtp::VisionMode v) {
  mtp::RunConfig c;
  c.path = mtp::hysteresisPath();
  c.vision = v;
  c.visionHz = 60;
  c.latencyS = 0.0167;
  return c;
}

// Whole hysteresis run (4.7 s simulated) with --vision model; counter "x_realtime" = simulated
// seconds per wall second.
void BM_SimulateHysteresisModel(benchmark::State& state) {
  const mtp::Setup setup = mtp::defaultSetup();
  const mtp::RunConfig cfg = benchConfig(mtp::VisionMode::Model);
  double simulated = 0;
  for (auto _ : state) {
    auto r = mtp::runSimulation(setup, cfg);
    benchmark::DoNotOptimize(r);
    simulated += r->completionS;
  }
  state.counters["x_realtime"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SimulateHysteresisModel)->Unit(benchmark::kMillisecond);

// One control tick of the loop (host + vision model + predictor + PID + plant).
void BM_LoopTickModel(benchmark::State& state) {
  mtp::RunConfig cfg = benchConfig(mtp::VisionMode::Model);
  cfg.path = mtp::linePath(20000, 0, 1000);
  cfg.safety.followingErrorUm = 0;
  auto core = mtp::LoopCore::create(mtp::defaultSetup(), cfg);
  for (auto _ : state) {
    (*core)->tick();
    if ((*core)->done()) {
      state.PauseTiming();
      core = mtp::LoopCore::create(mtp::defaultSetup(), cfg);
      state.ResumeTiming();
    }
  }
}
BENCHMARK(BM_LoopTickModel);

// One rendered vision frame: synthetic camera + cross-hairs estimator (+ code reader).
void BM_VisionRenderFrame(benchmark::State& state) {
  mtp::RunConfig cfg = benchConfig(mtp::VisionMode::Render);
  cfg.protocol = state.range(0) ? mtp::CommandProtocol::DigitalCode : mtp::CommandProtocol::Hybrid;
  mtp::TargetPlacement start{3 * 640 + 1, 512, 0, 0};
  const mtp::Setup setup = mtp::defaultSetup();
  mtp::VisionWorker worker(setup, cfg, start);
  mtp::FrameJob job;
  job.shown.placement = start;
  std::uint64_t i = 0;
  for (auto _ : state) {
    job.index = i;
    job.exposureMidNs = static_cast<std::int64_t>(i) * 16'700'000;
    job.truth = {static_cast<double>(i % 50), 0.5 * static_cast<double>(i % 30), 0};
    ++i;
    benchmark::DoNotOptimize(worker.process(job));
  }
}
BENCHMARK(BM_VisionRenderFrame)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace
