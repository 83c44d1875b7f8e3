// The blocks together: one axis under Smith-predictor control with delayed, intermittent vision
// (Fig 5.9 / 6.13): plant ≠ model, measurement every 1.15 s (f_V.B. ≈ 0.87 Hz) arriving 0.3 s
// after its exposure, PID of Fig 6.30 + lead-lag of eq. 6.15.
#include <gtest/gtest.h>

#include <cmath>

#include "mtp/control/AxisPlant.h"
#include "mtp/control/LeadLag.h"
#include "mtp/control/Pid.h"
#include "mtp/control/SmithPredictor.h"

namespace mtp {
namespace {

struct LoopResult {
  double finalUm;
  double maxAbsUm;
};

}  // namespace
LoopResult runLoop(double errorScale, double referenceUm, double seconds, bool continuous = false) {
  AxisPlantParams pp;
  if (continuous) pp.model.kind = PlantModelKind::Continuous;
  pp.model.arx.b0 *= 1.05;
  pp.model.motor.betaRadPerS2PerV *= 1.05;  // the real axis is 5 % stronger than the model
  AxisPlant plant(pp);
  SmithPredictorParams sp;
  if (continuous) sp.model.kind = PlantModelKind::Continuous;
  SmithPredictor predictor(sp);
  Pid pid;
  LeadLag leadLag;
  constexpr std::int64_t kTick = 1'000'000;
  constexpr int kVisionPeriod = 1150, kLatency = 300;
  std::int64_t pendingExposure = -1;
  double pendingValue = 0.0;
  LoopResult r{0.0, 0.0};
  for (int n = 1; n <= static_cast<int>(seconds * 1000); ++n) {
    const double u = leadLag.step(pid.step(errorScale * (referenceUm - predictor.feedback())));
    plant.step(u);
    predictor.step(u, n * kTick);
    if (n % kVisionPeriod == 0) {  // exposure now, result available kLatency ticks later
      pendingExposure = n * kTick;
      pendingValue = plant.positionUm();
    }
    if (pendingExposure >= 0 && n * kTick == pendingExposure + kLatency * kTick) {
      EXPECT_TRUE(predictor.applyMeasurement(pendingValue, pendingExposure).ok());
      pendingExposure = -1;
    }
    r.maxAbsUm = std::max(r.maxAbsUm, std::abs(plant.positionUm()));
  }
  r.finalUm = plant.positionUm();
  return r;
}

namespace {
TEST(SmithLoop, ConvergesToReferenceDespiteModelErrorAndSlowVision) {
  // Fig 6.30 gains on the error in µm: the PID saturates on every correction step and the lead-lag
  // smooths it; the corrections d̄ converge geometrically (≈ 5 % residual per measurement).
  const LoopResult r = runLoop(1.0, 100.0, 40.0);
  EXPECT_NEAR(r.finalUm, 100.0, 0.5);
  EXPECT_LT(r.maxAbsUm, 105.0);
}

TEST(SmithLoop, WithoutVisionTheModelErrorRemains) {
  // Same loop, but the measurements never arrive: the model reaches 100 µm, the axis does not.
  AxisPlantParams pp;
  pp.model.arx.b0 *= 1.05;
  AxisPlant plant(pp);
  SmithPredictor predictor;
  Pid pid;
  LeadLag leadLag;
  for (int n = 1; n <= 40000; ++n) {
    const double u = leadLag.step(pid.step(100.0 - predictor.feedback()));
    plant.step(u);
    predictor.step(u, n * 1'000'000LL);
  }
  EXPECT_NEAR(predictor.feedback(), 100.0, 1.0);
  // Same input, linear axes: the stronger plant ends 5 % further out.
  EXPECT_NEAR(plant.positionUm(), 1.05 * predictor.modelOutput(), 0.5);
}

}  // namespace
}  // namespace mtp
