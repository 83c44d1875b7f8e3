// One 1 kHz control tick of one axis: Smith predictor feedback + PID + lead-lag + predictor update
// (the work the control thread does per axis per tick; the plant step is simulated separately).
#include <benchmark/benchmark.h>

#include <cmath>

#include "mtp/control/AxisPlant.h"
#include "mtp/control/LeadLag.h"
#include "mtp/control/Pid.h"
#include "mtp/control/SmithPredictor.h"

static void BM_ControlTick(benchmark::State& state) {
  mtp::SmithPredictor predictor;
  mtp::Pid pid;
  mtp::LeadLag leadLag;
  std::int64_t tNs = 0;
  double reference = 50.0;
  for (auto _ : state) {
    tNs += 1'000'000;
    const double u = leadLag.step(pid.step(reference - predictor.feedback()));
    predictor.step(u, tNs);
    if ((tNs / 1'000'000) % 1000 == 0) {  // a late vision measurement once a second
      benchmark::DoNotOptimize(predictor.applyMeasurement(predictor.modelOutput() + 0.5, tNs - 300'000'000));
      reference = -reference;
    }
    benchmark::DoNotOptimize(u);
  }
}
BENCHMARK(BM_ControlTick);

static void BM_AxisPlantStepWithFriction(benchmark::State& state) {
  mtp::AxisPlantParams p;
  p.friction.enabled = true;
  mtp::AxisPlant plant(p);
  double n = 0;
  for (auto _ : state) {
    n += 1.0;
    benchmark::DoNotOptimize(plant.step(5.0 * std::sin(n * 0.01)));
  }
}
BENCHMARK(BM_AxisPlantStepWithFriction);
