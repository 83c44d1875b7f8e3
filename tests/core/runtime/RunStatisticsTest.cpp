// RunStatistics: which ticks count as path deviation.
#include "mtp/runtime/RunStatistics.h"

#include <gtest/gtest.h>

#include "mtp/command/PathGenerators.h"

namespace mtp {
namespace {

TEST(RunStatistics, DeviationPastThePathsEndIsTheSettlingDeviationNotThePathsMaximum) {
  // A run finished at the path's end when one tick's error was under 1 µm, else it settled first
  // and the stage's overshoot past the end point counted as path deviation: the same run gave
  // 3.0 or 11.5 µm. The path's maximum now ends with the path; the overshoot is reported apart.
  const PathPlan path = linePath(1000, 0, 1000);  // (0, 0) → (1000, 0) µm in 1 s
  const double T = path.durationS();
  ASSERT_GT(T, 0.5);
  RunStatistics stats(&path, 0.001);
  const Pose2 none{0, 0, 0};
  std::int64_t tNs = 0;
  for (double t = 0; t < T; t += 0.01, tNs += 10'000'000)
    stats.addTick(tNs, Pose2{1000 * t / T, 2.0, 0}, none, t, true, false);  // 2 µm off the line
  stats.addTick(tNs, Pose2{1011.5, 0, 0}, none, T, true, false);            // 11.5 µm past its end
  stats.addTick(tNs + 1'000'000, Pose2{1030, 0, 0}, none, T, false, true);  // finished: not counted
  RunSummary s;
  stats.fill(s, T + 0.05, T + 0.05);
  EXPECT_NEAR(s.maxDevUm, 2.0, 1e-9);
  EXPECT_NEAR(s.rmsDevUm, 2.0, 1e-9);
  EXPECT_NEAR(s.settleDevUm, 11.5, 1e-9);
}

}  // namespace
}  // namespace mtp
