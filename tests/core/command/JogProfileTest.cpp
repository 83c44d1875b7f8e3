#include "mtp/command/CommandErrc.h"
#include "mtp/command/JogProfile.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace mtp {
namespace {

constexpr double kDt = 0.005;  // the workbench streams jogs at 200 Hz

struct Trace {
  std::vector<double> p;
  double maxSpeed = 0;
  double maxAccel = 0;  // from the profile's own velocities, the last step excluded
  double durationS = 0;
};

Trace run(JogProfile& j, double limitS = 60) {
  Trace t;
  double v0 = j.velocity();
  for (double tS = 0; tS < limitS && !j.done(); tS += kDt) {
    t.p.push_back(j.advance(kDt));
    t.maxSpeed = std::max(t.maxSpeed, std::abs(j.velocity()));
    if (!j.done()) t.maxAccel = std::max(t.maxAccel, std::abs(j.velocity() - v0) / kDt);
    v0 = j.velocity();
    t.durationS = tS + kDt;
  }
  return t;
}

TEST(JogProfile, RestToRestMoveIsATrapezoidEndingExactlyOnTheGoal) {
  const JogLimits l{.speed = 500, .accel = 2500};
  JogProfile j(100.0, l);
  j.moveTo(1100.0);  // 1000 µm: 0.2 s ramps (100 µm each) and 1.6 s at 500 µm/s
  const Trace t = run(j);
  ASSERT_TRUE(j.done());
  EXPECT_DOUBLE_EQ(j.position(), 1100.0);
  EXPECT_LE(t.maxSpeed, 500.0 + 1e-9);
  EXPECT_GT(t.maxSpeed, 499.0);
  EXPECT_LE(t.maxAccel, 2500.0 * (1 + 1e-9));
  EXPECT_NEAR(t.durationS, JogProfile::moveDurationS(1000, l), 3 * kDt);
  EXPECT_NEAR(JogProfile::moveDurationS(1000, l), 2.2, 1e-12);
  // Monotonic, and no sample step larger than v_max·Δt (no raw step reaches the loop).
  for (size_t i = 1; i < t.p.size(); ++i) {
    EXPECT_GE(t.p[i], t.p[i - 1]);
    EXPECT_LE(t.p[i] - t.p[i - 1], 500 * kDt + 1e-9);
  }
}

TEST(JogProfile, ShortMoveIsATriangleAndNegativeMovesMirror) {
  const JogLimits l{.speed = 1000, .accel = 1000};
  JogProfile j(0.0, l);
  j.moveTo(-10.0);  // 10 µm < v²/a: triangle, peak √(a·d) = 100 µm/s, 2·√(d/a) = 0.2 s
  const Trace t = run(j);
  EXPECT_DOUBLE_EQ(j.position(), -10.0);
  EXPECT_NEAR(t.maxSpeed, 100.0, 6.0);
  EXPECT_NEAR(t.durationS, 0.2, 3 * kDt);
  EXPECT_LE(*std::max_element(t.p.begin(), t.p.end()), 0.0);
  EXPECT_GE(*std::min_element(t.p.begin(), t.p.end()), -10.0);
}

TEST(JogProfile, StopBrakesAtTheAccelerationAndGoalChangesTurnRound) {
  const JogLimits l{.speed = 400, .accel = 2000};
  JogProfile j(0.0, l);
  j.moveTo(25000);                               // press-and-hold: towards the travel limit
  for (int i = 0; i < 200; ++i) j.advance(kDt);  // 1 s: cruising
  EXPECT_DOUBLE_EQ(j.velocity(), 400.0);
  const double p0 = j.position();
  j.stop();  // release: v²/(2a) = 40 µm further
  EXPECT_NEAR(j.goal(), p0 + 40.0, 1e-9);
  const Trace t = run(j);
  EXPECT_DOUBLE_EQ(j.position(), p0 + 40.0);
  EXPECT_LE(t.maxAccel, 2000.0 * (1 + 1e-9));
  EXPECT_NEAR(t.durationS, 0.2, 3 * kDt);

  // A goal behind a moving axis: it brakes first (never a velocity jump), then comes back.
  j.moveTo(p0 + 1000);
  for (int i = 0; i < 100; ++i) j.advance(kDt);
  const double v = j.velocity();
  EXPECT_GT(v, 0);
  j.moveTo(0.0);
  const double before = j.position();
  j.advance(kDt);
  EXPECT_NEAR(j.velocity(), v - 2000 * kDt, 1e-9);
  EXPECT_GT(j.position(), before);
  run(j);
  EXPECT_DOUBLE_EQ(j.position(), 0.0);
}

TEST(JogProfile, RefusesBadLimitsAndKeepsTheOldOnes) {
  JogProfile j(0.0, {.speed = 100, .accel = 1000});
  EXPECT_FALSE(j.setLimits({.speed = 0, .accel = 1000}).ok());
  EXPECT_FALSE(j.setLimits({.speed = 100, .accel = std::nan("")}).ok());
  const Status s = j.setLimits({.speed = -5, .accel = 1});
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().code, CommandErrc::BadJog);
  EXPECT_NE(s.error().message.find("speed"), std::string::npos);
  EXPECT_DOUBLE_EQ(j.limits().speed, 100.0);
  j.moveTo(std::nan(""));  // ignored
  EXPECT_TRUE(j.done());
  j.reset(42);
  EXPECT_DOUBLE_EQ(j.position(), 42);
  EXPECT_DOUBLE_EQ(j.advance(kDt), 42);
}

}  // namespace
}  // namespace mtp
