#include "mtp/hw/DeviceClockMapping.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <random>

namespace mtp {
namespace {

// A camera at `rateHz` whose clock runs `driftPpm` fast against the host's and starts at an
// arbitrary count; each frame's timestamp marks its exposure start. The frame arrives after the
// fixed delay plus a heavy-tailed variable delay: exponential (mean 1.5 ms) and, for 3 % of the
// frames, 5–15 ms more (a loaded PC: 2–5 ms late, tails to 17 ms).
struct SyntheticCamera {
  double rateHz = 60;
  double driftPpm = 100;
  std::int64_t fixedDelayNs = 2'000'000;
  std::int64_t deviceStartNs = 123'456'789'012;
  std::int64_t hostStartNs = 5'000'000'000;
  std::mt19937_64 rng{42};

  std::int64_t hostEventNs(int i) const { return hostStartNs + static_cast<std::int64_t>(i * 1e9 / rateHz); }
  std::int64_t deviceNs(int i) const {
    return deviceStartNs +
           static_cast<std::int64_t>(std::llround((hostEventNs(i) - hostStartNs) * (1 + driftPpm * 1e-6)));
  }
  std::int64_t arrivalNs(int i) {
    std::exponential_distribution<double> jitter(1.0 / 1.5e6);
    std::uniform_real_distribution<double> u(0, 1);
    double j = jitter(rng);
    if (u(rng) < 0.03) j += 5e6 + 10e6 * u(rng);
    return hostEventNs(i) + fixedDelayNs + static_cast<std::int64_t>(j);
  }
};

TEST(DeviceClockMapping, MidExposureWithin0p2msOver60sOfJitteredArrivalsAt100ppmDrift) {
  SyntheticCamera cam;
  DeviceClockMapping map({.fixedDelayNs = cam.fixedDelayNs, .windowNs = 20'000'000'000});
  const std::int64_t exposureNs = 4'000'000;
  double maxErrNs = 0, maxErrWarmUpNs = 0;
  const int warmUp = static_cast<int>(2 * cam.rateHz);  // the envelope forms over the first 2 s
  int underestimated = 0;
  const int frames = static_cast<int>(60 * cam.rateHz);
  for (int i = 0; i < frames; ++i) {
    const std::int64_t d = cam.deviceNs(i);
    map.addArrival(d, cam.arrivalNs(i));
    // Causal: the frame is mapped as soon as it arrived, with what was known then.
    const std::int64_t mid = map.midExposureNs(d, exposureNs, TimestampMark::ExposureStart);
    const double err = std::abs(static_cast<double>(mid - (cam.hostEventNs(i) + exposureNs / 2)));
    if (i < warmUp)
      maxErrWarmUpNs = std::max(maxErrWarmUpNs, err);
    else
      maxErrNs = std::max(maxErrNs, err);
    if (i >= warmUp && err > static_cast<double>(map.estimatedErrorNs(d))) ++underestimated;
  }
  EXPECT_LE(maxErrNs, 0.2e6) << "max |error| after the first 2 s, ns";
  // The first frame's own delay (up to 17 ms here) is all the first estimate knows.
  EXPECT_LE(maxErrWarmUpNs, 17e6) << "max |error| in the first 2 s, ns";
  EXPECT_NEAR(map.driftEstimate(), 100e-6, 5e-6);
  std::cout << "[ clock map ] 60 s at 60 Hz, 100 ppm: max |error| " << maxErrNs / 1e3 << " µs after 2 s, "
            << maxErrWarmUpNs / 1e3 << " µs in the first 2 s\n";
  // The reported error bounds most of the actual errors and is itself small.
  EXPECT_LE(underestimated, frames / 10);
  EXPECT_LE(map.estimatedErrorNs(cam.deviceNs(frames - 1)), 200'000);
}

TEST(DeviceClockMapping, WithoutVariableDelayTheMapIsExactAndMarksShiftByHalfTheExposure) {
  DeviceClockMapping map({.fixedDelayNs = 1'000'000, .windowNs = 10'000'000'000});
  for (std::int64_t i = 0; i < 300; ++i) {
    const std::int64_t host = 1'000'000'000 + i * 10'000'000;
    const std::int64_t dev = 77 + static_cast<std::int64_t>(std::llround(i * 10'000'000 * (1 - 50e-6)));
    map.addArrival(dev, host + 1'000'000);
    EXPECT_NEAR(static_cast<double>(map.hostTimeNs(dev)), static_cast<double>(host), 2.0) << i;
    EXPECT_EQ(map.midExposureNs(dev, 2'000'000, TimestampMark::ExposureStart), map.hostTimeNs(dev) + 1'000'000);
    EXPECT_EQ(map.midExposureNs(dev, 2'000'000, TimestampMark::ExposureEnd), map.hostTimeNs(dev) - 1'000'000);
  }
  EXPECT_NEAR(map.driftEstimate(), -50e-6, 1e-7);
}

TEST(DeviceClockMapping, ADeviceClockThatGoesBackwardsRestartsTheMapping) {
  DeviceClockMapping map;
  EXPECT_FALSE(map.ready());
  EXPECT_EQ(map.estimatedErrorNs(0), 1'000'000'000);
  for (std::int64_t i = 0; i < 10; ++i) map.addArrival(1'000'000'000 + i * 1'000'000, 5'000'000'000 + i * 1'000'000);
  EXPECT_EQ(map.windowFrames(), 10u);
  map.addArrival(500, 5'100'000'000);  // camera reset
  EXPECT_EQ(map.restarts(), 1u);
  EXPECT_EQ(map.windowFrames(), 1u);
  EXPECT_EQ(map.hostTimeNs(500), 5'100'000'000);
}

TEST(DeviceClockMapping, TheWindowSlidesSoAChangedDriftIsFollowed) {
  // 30 s at +100 ppm, then the oscillator settles to −100 ppm: with a 5 s window the map follows.
  DeviceClockMapping map({.fixedDelayNs = 0, .windowNs = 5'000'000'000});
  std::int64_t dev = 0, host = 0;
  for (int i = 0; i < 6000; ++i) {
    const double ppm = i < 3000 ? 100 : -100;
    host += 10'000'000;
    dev += static_cast<std::int64_t>(std::llround(10'000'000 * (1 + ppm * 1e-6)));
    map.addArrival(dev, host);
  }
  EXPECT_NEAR(map.driftEstimate(), -100e-6, 1e-6);
  EXPECT_NEAR(static_cast<double>(map.hostTimeNs(dev)), static_cast<double>(host), 10.0);
}

}  // namespace
}  // namespace mtp
