// The main window drives a real simulated run (core/runtime RunSession on its own threads): plots
// fill, a parameter change reaches the loop at a safe point, the e-stop stops it and latches.
#include <gtest/gtest.h>

#include <QComboBox>
#include <QSignalSpy>
#include <QTest>
#include <algorithm>
#include <cmath>

#include "mtp/widgets/MainWindow.h"
#include "mtp/widgets/ParametersPanel.h"
#include "mtp/widgets/PathPlot.h"
#include "mtp/widgets/RunController.h"
#include "mtp/widgets/RunPanel.h"
#include "mtp/widgets/TimePlot.h"

TEST(Workbench, SimulatedRunFillsPlotsTakesParametersAndEStops) {
  mtp::MainWindow w;
  w.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&w));
  // The cheap vision model keeps the test light on a loaded machine; the code path is the same.
  auto* vision = w.runPanel()->findChild<QComboBox*>("visionCombo");
  ASSERT_NE(vision, nullptr);
  vision->setCurrentIndex(vision->findData(int(mtp::VisionMode::Model)));
  ASSERT_TRUE(w.runPanel()->selectPath("hysteresis"));

  std::vector<mtp::TickSample> ticks;
  QObject::connect(w.controller(), &mtp::RunController::ticksDrained,
                   [&](const std::vector<mtp::TickSample>& t) { ticks.insert(ticks.end(), t.begin(), t.end()); });
  QString error;
  ASSERT_TRUE(w.startRun(&error)) << error.toStdString();
  ASSERT_TRUE(QTest::qWaitFor([&] { return ticks.size() > 300 && w.velocityPlot()->pointCount() > 20; }, 10000));
  EXPECT_GT(w.pathPlot()->pointCount(), w.pathPlot()->desiredCount());
  EXPECT_GT(w.voltagePlot()->pointCount(), 0);
  EXPECT_GT(w.predictorPlot()->pointCount(), 0);

  // Parameter change → the loop: a drive saturation of 0.2 V bounds every later tick's voltage.
  mtp::ControllerParams p = w.parametersPanel()->params();
  p.saturationV = 0.2;
  w.parametersPanel()->setParams(p);
  emit w.parametersPanel()->applyRequested(w.parametersPanel()->params());
  EXPECT_DOUBLE_EQ(w.controller()->controller().saturationV, 0.2);
  const size_t before = ticks.size();
  ASSERT_TRUE(QTest::qWaitFor([&] { return ticks.size() > before + 400; }, 10000));
  double maxAfter = 0;
  for (size_t i = before + 100; i < ticks.size(); ++i)
    for (double v : ticks[i].voltage) maxAfter = std::max(maxAfter, std::abs(v));
  EXPECT_LE(maxAfter, 0.2 + 1e-9);

  // E-stop (F1, application-wide): the run stops with the e-stop fault and start is refused until reset.
  QSignalSpy ended(w.controller(), &mtp::RunController::runEnded);
  QTest::keyClick(&w, Qt::Key_F1);
  EXPECT_TRUE(w.controller()->eStopLatched());
  ASSERT_TRUE(QTest::qWaitFor([&] { return ended.count() > 0; }, 5000));
  ASSERT_TRUE(w.lastSummary().has_value());
  const auto& faults = w.lastSummary()->faults;
  EXPECT_NE(std::find(faults.begin(), faults.end(), mtp::Fault::EStop), faults.end());
  EXPECT_FALSE(w.controller()->active());
  EXPECT_FALSE(w.startRun(&error));
  EXPECT_TRUE(error.contains("e-stop"));
  w.controller()->resetEStop();
  EXPECT_FALSE(w.controller()->eStopLatched());
}
