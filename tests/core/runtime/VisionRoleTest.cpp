// VisionRole::inExposureWindow: the exposure grid of a free-running hardware camera predicted from
// its delivered frames (period from their spacing, eq. VR-1), on hand-made frames.
#include "mtp/runtime/VisionRole.h"

#include <gtest/gtest.h>

namespace mtp {
namespace {

constexpr std::int64_t kMs = 1'000'000;

RunConfig renderConfig() {
  RunConfig c;
  c.vision = VisionMode::Render;
  c.visionHz = 60;
  return c;
}

// Hands `f` to the role as the vision thread would and lets the loop take it.
void deliverOne(VisionRole& role, const FrameSample& f) {
  ASSERT_TRUE(role.results().tryPush(f));
  int delivered = 0;
  role.deliver(f.exposureMidNs + 30 * kMs,
               [&](const FrameSample&, const Eigen::Vector2d&, const ShownTarget*) { ++delivered; });
  ASSERT_EQ(delivered, 1);
}

FrameSample stamped(std::int64_t midNs, std::int64_t halfWindowNs) {
  FrameSample f;
  f.exposureMidNs = midNs;
  f.exposureHalfWindowNs = halfWindowNs;
  f.valid = true;
  return f;
}

TEST(VisionRole, PredictsTheExposureWindowsOfAFreeRunningCameraFromItsFramesSpacing) {
  VisionRole role(renderConfig(), 1e-3, nullptr);
  const std::int64_t period = 16'666'667, w = 3 * kMs, t0 = 10'000 * kMs;
  EXPECT_FALSE(role.inExposureWindow(t0));  // no frame yet
  deliverOne(role, stamped(t0, w));
  EXPECT_FALSE(role.inExposureWindow(t0));  // one frame: no period yet
  // Every second frame, then one in between (the loop took the newest): the period is the
  // shortest spacing, not the first one seen.
  deliverOne(role, stamped(t0 + 2 * period, w));
  deliverOne(role, stamped(t0 + 3 * period, w));
  deliverOne(role, stamped(t0 + 5 * period, w));
  // Three periods after the last frame: inside its window, at its edge, and between windows.
  const std::int64_t next = t0 + 8 * period;
  EXPECT_TRUE(role.inExposureWindow(next));
  EXPECT_TRUE(role.inExposureWindow(next - w + kMs / 10));
  EXPECT_TRUE(role.inExposureWindow(next + w - kMs / 10));
  EXPECT_FALSE(role.inExposureWindow(next + w + kMs / 2));
  EXPECT_FALSE(role.inExposureWindow(next - w - kMs / 2));
  EXPECT_FALSE(role.inExposureWindow(next + period / 2));
}

TEST(VisionRole, ExposureWindowsOfCamerasWithoutAWindowOrCoveringThePeriodAreNotWaitedFor) {
  const std::int64_t period = 10 * kMs, t0 = 5'000 * kMs;
  VisionRole synthetic(renderConfig(), 1e-3, nullptr);  // a camera exposed at an instant: w = 0
  deliverOne(synthetic, stamped(t0, 0));
  deliverOne(synthetic, stamped(t0 + period, 0));
  EXPECT_FALSE(synthetic.inExposureWindow(t0 + 2 * period));
  VisionRole wide(renderConfig(), 1e-3, nullptr);  // windows over 80 % of the period: no gap to wait for
  deliverOne(wide, stamped(t0, 9 * kMs / 2));
  deliverOne(wide, stamped(t0 + period, 9 * kMs / 2));
  EXPECT_FALSE(wide.inExposureWindow(t0 + 2 * period));
}

}  // namespace
}  // namespace mtp
