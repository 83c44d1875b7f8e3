// SafetyMonitor's rule table on hand-made inputs: the blind-travel rule of vision loss, and its
// distance for a run (SafetyRules::forRun).
#include "mtp/runtime/SafetyMonitor.h"

#include <gtest/gtest.h>

namespace mtp {
namespace {

SafetyInputs driving() {
  SafetyInputs in;
  in.driving = true;
  in.visionFeedback = true;
  return in;
}

TEST(SafetyMonitor, BlindTravelOverTheDistanceIsVisionLoss) {
  SafetyRules rules;
  rules.limits.followingErrorUm = 0;
  rules.limits.visionEncoderUm = 0;
  rules.visionLossUm = 100;
  const SafetyMonitor m(rules);
  SafetyInputs in = driving();
  in.blindTravelUm = 99.9;
  EXPECT_EQ(m.check(in), 0u);
  in.blindTravelUm = 100.1;
  EXPECT_EQ(m.check(in), SafetyMonitor::bit(Fault::VisionLoss));
  in.driving = false;  // a loop-quality rule: not while jogging or e-stopped
  EXPECT_EQ(m.check(in), 0u);
  in = driving();
  in.blindTravelUm = 1e6;
  in.visionFeedback = false;  // encoder feedback does not travel blind
  EXPECT_EQ(m.check(in), 0u);
  SafetyRules off = rules;
  off.visionLossUm = 0;
  in = driving();
  in.blindTravelUm = 1e6;
  EXPECT_EQ(SafetyMonitor(off).check(in), 0u);
}

TEST(SafetyMonitor, AHardwareCameraTravelsBlindForItsDeliveryTailToo) {
  RunConfig c;
  c.vision = VisionMode::Render;
  c.visionHz = 60;
  c.latencyS = 0.0167;
  c.safety.visionLossUm = 100;
  PathPlan fast{"fast", {{0, 0, 0, 0}, {1, 10'000, 0, 0}}};  // 10 mm/s
  const double direct = SafetyRules::forRun(c, fast).visionLossUm;
  EXPECT_NEAR(direct, 10'000 * (2.0 / 60 + 0.0167), 1e-6);
  c.cameraSource = "aravis:127.0.0.1";
  const double hardware = SafetyRules::forRun(c, fast).visionLossUm;
  EXPECT_NEAR(hardware - direct, 10'000 * SafetyRules::kHardwareCameraTailS, 1e-6);
  // A slow path keeps the profile's floor either way.
  PathPlan slow{"slow", {{0, 0, 0, 0}, {1, 100, 0, 0}}};
  EXPECT_EQ(SafetyRules::forRun(c, slow).visionLossUm, 100);
}

}  // namespace
}  // namespace mtp
