// SafetyMonitor's rule table on hand-made inputs: the blind-travel rule of vision loss.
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

}  // namespace
}  // namespace mtp
