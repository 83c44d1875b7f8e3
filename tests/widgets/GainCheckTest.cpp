// The check before controller gains are applied (issue 19): margins from the profile's model Ĝ,
// confirmation when a loop becomes unstable or a gain more than doubles; the main window asks
// before anything reaches the loop.
#include <gtest/gtest.h>

#include <QApplication>

#include "mtp/widgets/EStopState.h"
#include "mtp/widgets/GainCheck.h"
#include "mtp/widgets/MainWindow.h"
#include "mtp/widgets/ParametersPanel.h"
#include "mtp/widgets/RunController.h"

using namespace mtp;

TEST(GainCheck, DefaultGainsHavePositiveMarginsAndSmallChangesNeedNoConfirmation) {
  RunConfig run;  // default model (eq. 5.10), predictor on
  ControllerParams now, next;
  next.x.kp = 0.1;  // ×1.25
  const GainCheck c = GainCheck::evaluate(now, next, run);
  ASSERT_EQ(c.axes().size(), 3u);
  const GainCheck::Axis& x = c.axes()[0];
  ASSERT_TRUE(x.before && x.after);
  ASSERT_TRUE(x.after->phaseMarginDeg);
  EXPECT_GT(*x.after->phaseMarginDeg, 0.0);
  EXPECT_FALSE(c.unstable());
  EXPECT_FALSE(c.needsConfirmation()) << c.text().toStdString();
  EXPECT_NEAR(c.delayS(), 0.001, 1e-12);  // predictor on: one control period
}

TEST(GainCheck, KpTwentyFiveTimesIsConfirmedAndNamed) {
  RunConfig run;
  ControllerParams now, next;
  next.x.kp = 2.0;  // the 0.08 → 2.0
  const GainCheck c = GainCheck::evaluate(now, next, run);
  EXPECT_TRUE(c.needsConfirmation());
  ASSERT_FALSE(c.axes()[0].doubled.isEmpty());
  EXPECT_TRUE(c.text().contains("K_p 0.08 → 2")) << c.text().toStdString();
  EXPECT_TRUE(c.axes()[1].doubled.isEmpty()) << "Y unchanged";
}

TEST(GainCheck, WithoutThePredictorTheDelayedLoopIsUnstable) {
  RunConfig run;
  run.predictor = false;  // the vision delay is in the loop: latency + ½ vision period + 1 ms
  ControllerParams now, next;
  next.x.kp = 2.0;
  const GainCheck c = GainCheck::evaluate(now, next, run);
  EXPECT_NEAR(c.delayS(), 0.0167 + 0.5 / 60.0 + 0.001, 1e-9);
  const GainCheck::Axis& x = c.axes()[0];
  ASSERT_TRUE(x.phaseMarginAfterDeg);
  // 26 ms at ω_c ≈ 420 rad/s is more than a turn of lag: the wrapped margin (Margins) looks healthy,
  // the unwrapped one is far below 0.
  EXPECT_LT(*x.phaseMarginAfterDeg, -180.0);
  EXPECT_TRUE(x.unstableAfter);
  EXPECT_TRUE(c.unstable());
  EXPECT_TRUE(c.text().contains("UNSTABLE")) << c.text().toStdString();
  // The same gains with the predictor (the model loop, 1 ms) keep a positive margin.
  const GainCheck withPredictor = GainCheck::evaluate(now, next, RunConfig{});
  ASSERT_TRUE(withPredictor.axes()[0].phaseMarginAfterDeg);
  EXPECT_GT(*withPredictor.axes()[0].phaseMarginAfterDeg, 0.0);
  EXPECT_FALSE(withPredictor.unstable()) << withPredictor.text().toStdString();
}

TEST(GainCheck, MainWindowAsksBeforeApplyingAndKeepsTheGainsOnCancel) {
  EStopState::application()->reset();
  MainWindow w;
  int asked = 0;
  bool answer = false;
  w.setGainConfirmation([&](const GainCheck&) {
    ++asked;
    return answer;
  });
  const double kp0 = w.controller()->controller().x.kp;
  ControllerParams p = w.controller()->controller();
  p.x.kp = kp0 * 25;
  EXPECT_FALSE(w.applyGains(p));
  EXPECT_EQ(asked, 1);
  EXPECT_DOUBLE_EQ(w.controller()->controller().x.kp, kp0) << "cancelled: nothing applied";
  answer = true;
  EXPECT_TRUE(w.applyGains(p));
  EXPECT_EQ(asked, 2);
  EXPECT_DOUBLE_EQ(w.controller()->controller().x.kp, kp0 * 25);
  // A small change is applied without asking (the margins are shown all the same).
  p.x.kp = kp0 * 26;
  EXPECT_TRUE(w.applyGains(p));
  EXPECT_EQ(asked, 2);
}
