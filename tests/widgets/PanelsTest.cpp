// Live plots (ring buffer in seconds, pause, export of the visible range), run panel, parameters, jog.
#include <gtest/gtest.h>

#include <qcustomplot.h>

#include <QAction>
#include <QApplication>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFile>
#include <QKeyEvent>
#include <QLabel>
#include <QPushButton>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTest>
#include <cmath>

#include "mtp/command/PathGenerators.h"
#include "mtp/widgets/JogPanel.h"
#include "mtp/widgets/MainWindow.h"
#include "mtp/widgets/ParametersPanel.h"
#include "mtp/widgets/PathPlot.h"
#include "mtp/widgets/RunPanel.h"
#include "mtp/widgets/TimePlot.h"

namespace {
mtp::RunProgress inState(mtp::RunState s) {
  mtp::RunProgress p;
  p.state = s;
  return p;
}
}  // namespace

TEST(TimePlot, KeepsOnlyTheLastWindowSecondsAndExportsTheVisibleRange) {
  mtp::TimePlot plot("v", "µm/s");
  const int a = plot.addSeries("a", Qt::blue);
  const int b = plot.addSeries("b", Qt::red);
  plot.setWindowS(2.0);
  for (int i = 0; i <= 500; ++i) {  // 5 s at 100 Hz
    plot.append(a, i * 0.01, i);
    if (i % 2 == 0) plot.append(b, i * 0.01, -i);
  }
  plot.refresh();
  // 2 s window: samples from t = 3.00 s on (201 of a, 101 of b).
  EXPECT_EQ(plot.pointCount(), 201 + 101);
  EXPECT_NEAR(plot.plot()->xAxis->range().lower, 3.0, 1e-9);
  plot.plot()->xAxis->setRange(4.0, 4.1);
  const QStringList lines = plot.visibleCsv().trimmed().split('\n');
  ASSERT_EQ(lines.size(), 1 + 11);  // header + t = 4.00 … 4.10
  EXPECT_EQ(lines[0], "t_s,a_um_s,b_um_s");
  EXPECT_EQ(lines[1], "4,400,-400");
  EXPECT_EQ(lines[2], "4.01,401,");

  QTemporaryDir dir;
  ASSERT_TRUE(dir.isValid());
  EXPECT_TRUE(plot.exportTo(dir.filePath("v.csv")));
  EXPECT_TRUE(plot.exportTo(dir.filePath("v.png")));
  EXPECT_GT(QFile(dir.filePath("v.png")).size(), 1000);
  QString error;
  EXPECT_FALSE(plot.exportTo(dir.filePath("v.bmpx"), &error));
  EXPECT_TRUE(error.contains("unknown export format"));
}

TEST(TimePlot, PauseDropsSamplesAndClearEmpties) {
  mtp::TimePlot plot("u", "V");
  const int s = plot.addSeries("u", Qt::blue);
  plot.append(s, 0.0, 1.0);
  plot.setPaused(true);
  plot.append(s, 0.1, 2.0);
  EXPECT_EQ(plot.pointCount(), 1);
  plot.setPaused(false);
  plot.append(s, 0.2, 3.0);
  EXPECT_EQ(plot.pointCount(), 2);
  plot.clear();
  EXPECT_EQ(plot.pointCount(), 0);
}

TEST(PathPlot, HoldsDesiredPathAndTrimsLiveCurves) {
  mtp::PathPlot plot;
  plot.setDesiredPath({{0, 0}, {100, 0}, {100, 50}});
  plot.setWindowS(1.0);
  for (int i = 0; i < 300; ++i) plot.appendActual(i * 0.01, i, 0.5 * i);
  plot.refresh();
  EXPECT_EQ(plot.desiredCount(), 3);
  EXPECT_NEAR(plot.pointCount(), 3 + 100, 1);  // 1 s of 100 Hz samples (boundary sample either way)
  plot.clear();
  EXPECT_EQ(plot.pointCount(), 3);  // clear keeps the plan
  EXPECT_TRUE(plot.visibleCsv().startsWith("series,t_s,x_um,y_um"));
}

TEST(RunPanel, BuiltinPathsAreCoresOneDefinition) {
  // The chooser lists core's names, in core's order, and runs core's plan for each: the same
  // plan `mtp simulate --path NAME` and `mtp-workbench --autorun NAME` run.
  mtp::RunPanel panel;
  QStringList core;
  for (const std::string& n : mtp::builtinPathNames()) core << QString::fromStdString(n);
  EXPECT_EQ(mtp::RunPanel::builtinPaths(), core);
  auto* combo = panel.findChild<QComboBox*>("pathCombo");
  ASSERT_NE(combo, nullptr);
  for (const QString& name : core) {
    EXPECT_GE(combo->findText(name), 0) << name.toStdString();
    ASSERT_TRUE(panel.selectPath(name)) << name.toStdString();
    auto plan = mtp::builtinPath(name.toStdString());
    ASSERT_TRUE(plan.ok());
    EXPECT_TRUE(panel.path() == *plan) << name.toStdString();
  }
  auto circle = mtp::builtinPath("circle");
  ASSERT_TRUE(circle.ok());
  double maxX = 0;
  for (const auto& p : circle->points) maxX = std::max(maxX, p.xUm);
  EXPECT_NEAR(maxX, 2000.0, 1.0) << "radius 1000 µm";
  auto unknown = mtp::builtinPath("circel");
  ASSERT_FALSE(unknown.ok());
  EXPECT_NE(unknown.error().message.find("circel"), std::string::npos);
  EXPECT_NE(unknown.error().message.find("point-to-point"), std::string::npos);
}

TEST(RunPanel, BuiltinsLoadAndBadFilesAreRefusedWithTheirLine) {
  mtp::RunPanel panel;
  EXPECT_EQ(panel.path().points.size(), 471u);  // hysteresis by default (Fig 6.14 reconstruction)
  EXPECT_TRUE(panel.pathWithinLimits());
  for (const QString& name : mtp::RunPanel::builtinPaths()) EXPECT_TRUE(panel.selectPath(name)) << name.toStdString();
  QTemporaryDir dir;
  const QString bad = dir.filePath("bad.csv");
  {
    QFile f(bad);
    ASSERT_TRUE(f.open(QIODevice::WriteOnly));
    f.write("t_s,x_um,y_um\n0,0,0\n0.1,abc,3\n");
  }
  EXPECT_FALSE(panel.selectPath(bad));
  auto* start = panel.findChild<QPushButton*>("startButton");
  ASSERT_NE(start, nullptr);
  EXPECT_FALSE(start->isEnabled());
  // A path beyond the travel limit is refused when it is loaded (limits are checked before the
  // path is sampled) and cannot be started.
  const QString far = dir.filePath("far.csv");
  {
    QFile f(far);
    ASSERT_TRUE(f.open(QIODevice::WriteOnly));
    f.write("t_s,x_um,y_um\n0,0,0\n100,40000,0\n");
  }
  EXPECT_FALSE(panel.selectPath(far));
  EXPECT_FALSE(start->isEnabled());
  EXPECT_TRUE(panel.selectPath("line"));
  EXPECT_TRUE(start->isEnabled());
  EXPECT_EQ(panel.config().pacing, mtp::Pacing::RealTime);
}

TEST(RunPanel, EStopButtonStaysEnabledAndLatches) {
  mtp::RunPanel panel;
  QSignalSpy eStop(&panel, &mtp::RunPanel::eStopRequested);
  auto* button = panel.findChild<QPushButton*>("eStopButton");
  auto* reset = panel.findChild<QPushButton*>("resetEStopButton");
  ASSERT_TRUE(button && reset);
  panel.showProgress(inState(mtp::RunState::Running));
  EXPECT_TRUE(button->isEnabled());
  QTest::mouseClick(button, Qt::LeftButton);
  EXPECT_EQ(eStop.count(), 1);
  panel.setEStopLatched(true);
  panel.showProgress(inState(mtp::RunState::Stopped));
  EXPECT_TRUE(button->isEnabled());
  EXPECT_TRUE(reset->isEnabled());
  EXPECT_FALSE(panel.findChild<QPushButton*>("startButton")->isEnabled());
  panel.setEStopLatched(false);
  EXPECT_TRUE(panel.findChild<QPushButton*>("startButton")->isEnabled());
}

TEST(ParametersPanel, RoundTripsControllerParamsWithinRanges) {
  mtp::ParametersPanel panel;
  mtp::ControllerParams p;
  p.x.kp = 0.25;
  p.y.tdS = 3.0;   // Fig 6.30: Td = 0.05 min
  p.x.lagS = 0.3;  // lag 0.005 min
  p.saturationV = 10.0;
  p.encoderAidedModel = false;
  p.x.integralResetUm = 55;  // not shown; carried through
  panel.setParams(p);
  EXPECT_EQ(panel.params(), p);
  QSignalSpy apply(&panel, &mtp::ParametersPanel::applyRequested);
  auto* kp = panel.findChild<QDoubleSpinBox*>("kpX");
  ASSERT_NE(kp, nullptr);
  kp->setValue(5000);  // beyond the range: clamped
  EXPECT_LE(kp->value(), 1000.0);
  kp->setValue(0.5);
  QTest::mouseClick(panel.findChild<QPushButton*>("applyParameters"), Qt::LeftButton);
  ASSERT_EQ(apply.count(), 1);
  EXPECT_DOUBLE_EQ(apply.first().first().value<mtp::ControllerParams>().x.kp, 0.5);
}

TEST(JogPanel, HoldsStepsGoesToAndTakesTheDocumentedKeys) {
  mtp::JogPanel jog;
  std::vector<std::pair<mtp::Axis, int>> holds;
  std::vector<mtp::Axis> releases;
  std::vector<std::pair<mtp::Axis, double>> steps;
  std::vector<mtp::Pose2> gotos;
  int stops = 0;
  QObject::connect(&jog, &mtp::JogPanel::holdPressed, [&](mtp::Axis a, int s) { holds.emplace_back(a, s); });
  QObject::connect(&jog, &mtp::JogPanel::holdReleased, [&](mtp::Axis a) { releases.push_back(a); });
  QObject::connect(&jog, &mtp::JogPanel::stepRequested, [&](mtp::Axis a, double d) { steps.emplace_back(a, d); });
  QObject::connect(&jog, &mtp::JogPanel::goToRequested, [&](const mtp::Pose2& p) { gotos.push_back(p); });
  QObject::connect(&jog, &mtp::JogPanel::stopRequested, [&] { ++stops; });

  // Continuous (the default): press = hold, release = brake.
  EXPECT_EQ(jog.stepUm(), 0.0);
  auto* xPlus = jog.findChild<QPushButton*>("jogXPlus");
  ASSERT_NE(xPlus, nullptr);
  QTest::mousePress(xPlus, Qt::LeftButton);
  EXPECT_TRUE(jog.isHolding());
  QTest::mouseRelease(xPlus, Qt::LeftButton);
  EXPECT_FALSE(jog.isHolding());
  ASSERT_EQ(holds.size(), 1u);
  EXPECT_EQ(holds[0], std::make_pair(mtp::Axis::X, +1));
  ASSERT_EQ(releases.size(), 1u);

  // Keys: arrows for X / Y, PgUp / PgDn for θ; auto-repeat ignored; Space stops.
  QTest::keyPress(&jog, Qt::Key_Left);
  QKeyEvent repeat(QEvent::KeyPress, Qt::Key_Left, Qt::NoModifier, QString(), true);
  QApplication::sendEvent(&jog, &repeat);
  QTest::keyRelease(&jog, Qt::Key_Left);
  QTest::keyPress(&jog, Qt::Key_PageUp);
  QTest::keyRelease(&jog, Qt::Key_PageUp);
  QTest::keyPress(&jog, Qt::Key_Down);
  QTest::keyRelease(&jog, Qt::Key_Down);
  QTest::keyClick(&jog, Qt::Key_Space);
  // Each release is debounced (kReleaseDebounceMs); a loaded machine runs the timers late.
  EXPECT_TRUE(QTest::qWaitFor([&] { return releases.size() >= 4; }, 5000));
  ASSERT_EQ(holds.size(), 4u) << "one hold per key press, repeats ignored";
  EXPECT_EQ(holds[1], std::make_pair(mtp::Axis::X, -1));
  EXPECT_EQ(holds[2], std::make_pair(mtp::Axis::Theta, +1));
  EXPECT_EQ(holds[3], std::make_pair(mtp::Axis::Y, -1));
  EXPECT_EQ(releases.size(), 4u);
  EXPECT_EQ(stops, 1);
  EXPECT_TRUE(mtp::JogPanel::keyHelp().contains("Page Up"));
  // An auto-repeat the platform does not flag (release + press at once) keeps the hold.
  QTest::keyPress(&jog, Qt::Key_Right);
  QTest::keyRelease(&jog, Qt::Key_Right);
  QTest::keyPress(&jog, Qt::Key_Right);
  QTest::qWait(mtp::JogPanel::kReleaseDebounceMs + 40);
  EXPECT_TRUE(jog.isHolding());
  EXPECT_EQ(holds.size(), 5u);
  QTest::keyRelease(&jog, Qt::Key_Right);
  EXPECT_TRUE(QTest::qWaitFor([&] { return !jog.isHolding(); }, 5000));
  EXPECT_FALSE(jog.isHolding());
  EXPECT_EQ(releases.size(), 5u);

  // Step mode: one step per press (θ: size · 1e-4 rad), no hold.
  jog.setStepUm(10.0);
  QTest::mouseClick(jog.findChild<QPushButton*>("jogYMinus"), Qt::LeftButton);
  QTest::keyClick(&jog, Qt::Key_PageDown);
  ASSERT_EQ(steps.size(), 2u);
  EXPECT_EQ(steps[0].first, mtp::Axis::Y);
  EXPECT_DOUBLE_EQ(steps[0].second, -10.0);
  EXPECT_EQ(steps[1].first, mtp::Axis::Theta);
  EXPECT_DOUBLE_EQ(steps[1].second, -1e-3);
  EXPECT_EQ(holds.size(), 5u);

  // Speeds with units; go to in µm / mrad, emitted in µm / rad.
  EXPECT_TRUE(jog.findChild<QDoubleSpinBox*>("jogSpeed")->suffix().contains("µm/s"));
  EXPECT_TRUE(jog.findChild<QDoubleSpinBox*>("jogThetaSpeed")->suffix().contains("mrad/s"));
  jog.findChild<QDoubleSpinBox*>("goToX")->setValue(150.0);
  jog.findChild<QDoubleSpinBox*>("goToY")->setValue(-20.0);
  jog.findChild<QDoubleSpinBox*>("goToTheta")->setValue(2.5);
  QTest::mouseClick(jog.findChild<QPushButton*>("jogGoTo"), Qt::LeftButton);
  ASSERT_EQ(gotos.size(), 1u);
  EXPECT_DOUBLE_EQ(gotos[0].x, 150.0);
  EXPECT_DOUBLE_EQ(gotos[0].y, -20.0);
  EXPECT_DOUBLE_EQ(gotos[0].theta, 2.5e-3);

  // Disabled: nothing; disabling during a hold releases it.
  jog.setStepUm(0.0);
  QTest::mousePress(xPlus, Qt::LeftButton);
  ASSERT_TRUE(jog.isHolding());
  jog.setEnabled(false);
  EXPECT_FALSE(jog.isHolding());
  EXPECT_EQ(releases.size(), 6u);
  QTest::mousePress(jog.findChild<QPushButton*>("jogYPlus"), Qt::LeftButton);
  EXPECT_FALSE(jog.isHolding());
  EXPECT_EQ(holds.size(), 6u);
}

TEST(TimePlot, CsvHeadersArePlainAsciiWithUnits) {
  // The main window's axis labels carry the unit in brackets ("v [µm/s]"): the header was
  // "v_x actual [v [µm/s]]".
  mtp::TimePlot v("Velocity", "v [µm/s]");
  v.addSeries("v_x actual", Qt::blue);
  v.addSeries("v_y desired", Qt::red);
  EXPECT_TRUE(v.visibleCsv().startsWith("t_s,v_x_actual_um_s,v_y_desired_um_s\n")) << v.visibleCsv().toStdString();
  EXPECT_EQ(mtp::TimePlot::csvColumn(QString::fromUtf8("d̄_x correction"), QString::fromUtf8("µm")),
            "dbar_x_correction_um");
  EXPECT_EQ(mtp::TimePlot::csvColumn(QString::fromUtf8("ē_y true (simulation)"), QString::fromUtf8("µm")),
            "ebar_y_true_simulation_um");
  EXPECT_EQ(mtp::TimePlot::csvColumn(QString::fromUtf8("u_θ"), "V"), "u_theta_V");
}

TEST(TimePlot, AllZeroSeriesGetsAReadableAxis) {
  mtp::TimePlot u("Control voltage", "u [V]");
  const int a = u.addSeries("u_x", Qt::blue);
  for (int i = 0; i < 50; ++i) u.append(a, i * 0.01, 0.0);
  u.refresh();
  EXPECT_NEAR(u.plot()->yAxis->range().lower, -1.0, 1e-12);  // was ±1e-9 (axis "1·10⁻⁹")
  EXPECT_NEAR(u.plot()->yAxis->range().upper, 1.0, 1e-12);
}

TEST(PathPlot, IdlePlotShowsTheWholeDesiredPath) {
  mtp::PathPlot plot;
  std::vector<QPointF> circle;
  for (int i = 0; i <= 100; ++i)
    circle.emplace_back(500 - 500 * std::cos(i * 0.0628318), 500 * std::sin(i * 0.0628318));
  plot.setDesiredPath(circle);  // no refresh(): idle, nothing drains
  EXPECT_LE(plot.plot()->xAxis->range().lower, 0.0);
  EXPECT_GE(plot.plot()->xAxis->range().upper, 1000.0);
  EXPECT_LE(plot.plot()->yAxis->range().lower, -500.0);
  EXPECT_GE(plot.plot()->yAxis->range().upper, 500.0);
}

TEST(TimePlot, LegendCanBeHiddenFromThePlotMenu) {
  mtp::TimePlot v("Velocity", "v [µm/s]");
  v.addSeries("v_x actual", Qt::blue);
  auto* legend = v.findChild<QAction*>("legendAction");
  ASSERT_NE(legend, nullptr);
  EXPECT_TRUE(v.plot()->legend->visible());
  legend->trigger();
  EXPECT_FALSE(v.plot()->legend->visible());
  legend->trigger();
  EXPECT_TRUE(v.plot()->legend->visible());
}

TEST(TimePlot, AViewShowsItsSeriesUnderItsLabelAndScalesToThemAlone) {
  mtp::TimePlot p("Predictor error", "d, e [um]");
  const int small = p.addSeries("e_x", Qt::blue);
  const int large = p.addSeries("d_x", Qt::red);
  EXPECT_TRUE(p.seriesShown(small));
  EXPECT_TRUE(p.seriesShown(large));  // no view: everything
  const int eView = p.addView("e", "e [um]", {small});
  EXPECT_EQ(p.findChild<QComboBox*>("plotView"), nullptr) << "one view needs no selector";
  const int dView = p.addView("d", "d [um]", {large});
  auto* box = p.findChild<QComboBox*>("plotView");
  ASSERT_NE(box, nullptr);
  EXPECT_EQ(box->count(), 2);
  for (int i = 0; i < 50; ++i) {
    p.append(small, i * 0.01, 0.001 * i);
    p.append(large, i * 0.01, 1000.0 * i);  // keeps its samples while hidden
  }
  p.refresh();
  EXPECT_EQ(p.view(), eView);
  EXPECT_FALSE(p.seriesShown(large));
  EXPECT_EQ(p.plot()->yAxis->label(), "e [um]");
  EXPECT_LT(p.plot()->yAxis->range().upper, 1.0) << "the hidden series stays out of the y range";
  EXPECT_FALSE(p.plot()->legend->hasItemWithPlottable(p.plot()->graph(large)));
  EXPECT_TRUE(p.plot()->legend->hasItemWithPlottable(p.plot()->graph(small)));
  box->setCurrentIndex(dView);
  EXPECT_EQ(p.view(), dView);
  EXPECT_TRUE(p.seriesShown(large));
  EXPECT_FALSE(p.seriesShown(small));
  EXPECT_EQ(p.plot()->yAxis->label(), "d [um]");
  EXPECT_GT(p.plot()->yAxis->range().upper, 40000.0);
  p.setView(eView);
  EXPECT_EQ(box->currentIndex(), eView);
  p.setView(7);  // out of range: ignored
  EXPECT_EQ(p.view(), eView);
}

TEST(RunPanel, ShowsTheLastRunsSummaryInFull) {
  // At 1280 px the status bar's room cut "run finished: max dev 2.94 µm, rms" before the rms.
  mtp::RunPanel panel;
  auto* label = panel.findChild<QLabel*>("lastRunLabel");
  ASSERT_NE(label, nullptr);
  EXPECT_TRUE(label->isHidden()) << "nothing before the first run";
  mtp::RunSummary s;
  s.finalState = mtp::RunState::Faulted;
  s.maxDevUm = 2.934;
  s.rmsDevUm = 0.751;
  s.completionS = 4.19;
  s.faults = {mtp::Fault::VisionLoss};
  const QString text = mtp::MainWindow::runSummaryText(s);
  EXPECT_EQ(text, QString::fromUtf8("faulted: max dev 2.93 µm, rms 0.75 µm, 4.2 s, faults: vision_loss"));
  panel.setLastRun(text);
  EXPECT_FALSE(label->isHidden());
  EXPECT_TRUE(label->wordWrap());
  EXPECT_TRUE(label->text().endsWith(text));
  panel.setLastRun({});
  EXPECT_TRUE(label->isHidden());
}
