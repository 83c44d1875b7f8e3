// Runtime benchmarks: virtual-clock closed loop (speed vs. real time) and one rendered vision frame.
#include <benchmark/benchmark.h>

#include "mtp/command/PathGenerators.h"
#include "mtp/runtime/LoopCore.h"
#include "mtp/runtime/RunBench.h"
#include "mtp/runtime/Simulation.h"
#include "mtp/runtime/VisionWorker.h"
#include "mtp/sim/SimulatedBench.h"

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

// A loop on its own simulated bench.
struct BenchLoop {
  std::unique_ptr<mtp::SimulatedBench> sim;
  std::unique_ptr<mtp::LoopCore> core;
  explicit BenchLoop(const mtp::RunConfig& cfg) {
    const mtp::Setup setup = mtp::defaultSetup();
    sim = std::move(mtp::makeRunBench(setup, cfg, false)).value();
    core = std::move(mtp::LoopCore::create(setup, cfg, sim->bench(), sim.get(), true)).value();
  }
};

// One control tick of the loop (host + vision model + predictor + PID) and one plant period.
void BM_LoopTickModel(benchmark::State& state) {
  mtp::RunConfig cfg = benchConfig(mtp::VisionMode::Model);
  cfg.path = mtp::linePath(20000, 0, 1000);
  cfg.safety.followingErrorUm = 0;
  auto loop = std::make_unique<BenchLoop>(cfg);
  for (auto _ : state) {
    (void)loop->sim->clock().waitUntil(loop->core->nowNs(), loop->core->periodNs());
    loop->core->tick();
    if (loop->core->done()) {
      state.PauseTiming();
      loop = std::make_unique<BenchLoop>(cfg);
      state.ResumeTiming();
    }
  }
}
BENCHMARK(BM_LoopTickModel);

// One rendered vision frame: the simulated bench's camera + cross-hairs estimator (+ code reader).
void BM_VisionRenderFrame(benchmark::State& state) {
  mtp::RunConfig cfg = benchConfig(mtp::VisionMode::Render);
  cfg.protocol = state.range(0) ? mtp::CommandProtocol::DigitalCode : mtp::CommandProtocol::Hybrid;
  const mtp::Setup setup = mtp::defaultSetup();
  mtp::SimulatedBench sim(setup, mtp::SimulationTruth::forRuns(1, 0.001));
  mtp::TargetState shown;
  shown.placement = sim.centrePlacement();
  (void)sim.lcd().show(shown);
  mtp::VisionWorker worker(setup, cfg, &sim.camera(), &sim.modelSensor());
  (void)sim.stage().drive({1.0, 0.5, 0});
  std::uint64_t i = 0;
  for (auto _ : state) {
    state.PauseTiming();
    (void)sim.clock().waitUntil(sim.stage().timeNs() + 16'700'000, 1'000'000);  // the stage moves on
    state.ResumeTiming();
    const mtp::FrameJob job{sim.stage().timeNs(), i++, 0.0};
    benchmark::DoNotOptimize(worker.process(job));
    if (i % 100 == 0) (void)sim.stage().drive({-1.0 * ((i / 100) % 2 ? 1 : -1), 0.5, 0});
  }
}
BENCHMARK(BM_VisionRenderFrame)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace
