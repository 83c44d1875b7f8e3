// Jog in the workbench (issue 19, Operating): works when idle (a hold run), ramped at the chosen
// speed (no raw steps reach the loop), "go to" an absolute position, refuses targets outside the
// profile's travel, and every jog, pause and resume is in the run's events; the GUI's summary and
// the report show the same run statistics.
#include <gtest/gtest.h>

#include <QComboBox>
#include <QStatusBar>
#include <QTemporaryDir>
#include <QTest>
#include <algorithm>
#include <cmath>

#include "mtp/io/RunFileReader.h"
#include "mtp/widgets/EStopState.h"
#include "mtp/widgets/JogDriver.h"
#include "mtp/widgets/JogPanel.h"
#include "mtp/widgets/MainWindow.h"
#include "mtp/widgets/ReportBuilder.h"
#include "mtp/widgets/RunController.h"
#include "mtp/widgets/RunPanel.h"
#include "mtp/widgets/RunStatusWidget.h"

namespace {

std::vector<mtp::EventRecord> eventsOf(const QString& file) {
  auto reader = mtp::RunFileReader::open(file.toStdString());
  EXPECT_TRUE(reader.ok()) << file.toStdString();
  if (!reader.ok()) return {};
  auto events = reader.value().events();
  return events.ok() ? events.value() : std::vector<mtp::EventRecord>{};
}

bool hasEvent(const std::vector<mtp::EventRecord>& events, const std::string& kind, const std::string& text = {}) {
  return std::any_of(events.begin(), events.end(), [&](const mtp::EventRecord& e) {
    return e.kind == kind && e.text.find(text) != std::string::npos;
  });
}

struct Bench {
  QTemporaryDir runs;
  mtp::MainWindow w;
  std::vector<mtp::TickSample> ticks;
  Bench() {
    mtp::EStopState::application()->reset();
    w.controller()->setRunDirectory(runs.path());
    auto* vision = w.runPanel()->findChild<QComboBox*>("visionCombo");
    vision->setCurrentIndex(vision->findData(int(mtp::VisionMode::Model)));
    QObject::connect(w.controller(), &mtp::RunController::ticksDrained,
                     [this](const std::vector<mtp::TickSample>& t) { ticks.insert(ticks.end(), t.begin(), t.end()); });
  }
};

}  // namespace

TEST(Jog, FromIdleStartsAHoldRunAndGoesToARampedTarget) {
  Bench b;
  mtp::MainWindow& w = b.w;
  w.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&w));
  ASSERT_FALSE(w.controller()->hasSession());
  EXPECT_TRUE(w.jogPanel()->isEnabled()) << "jog is offered when idle";

  // Outside the travel (profile default ±25 mm): refused with the key named, nothing started.
  const mtp::Status far = w.jogDriver()->goTo(mtp::Pose2{30000, 0, 0});
  ASSERT_FALSE(far.ok());
  EXPECT_NE(far.error().message.find("safety.travel_x_um"), std::string::npos) << far.error().message;
  EXPECT_NE(far.error().message.find("25000"), std::string::npos) << far.error().message;
  EXPECT_FALSE(w.controller()->hasSession());

  // Go to (200, −100) µm at 400 µm/s from idle: a hold run, the stage gets there on a ramp.
  ASSERT_TRUE(w.jogDriver()->setSpeeds(400, 5).ok());
  const mtp::Status go = w.jogDriver()->goTo(mtp::Pose2{200, -100, 0});
  ASSERT_TRUE(go.ok()) << go.error().message;
  EXPECT_TRUE(w.controller()->holdRun());
  ASSERT_TRUE(QTest::qWaitFor([&] { return !w.jogDriver()->moving(); }, 10000));
  QTest::qWait(600);  // settle
  EXPECT_NE(w.statusWidget()->text().indexOf("state: hold (jog)"), -1)
      << "a hold run is not shown as a paused run: " << w.statusWidget()->text().toStdString();
  ASSERT_TRUE(QTest::qWaitFor([&] { return !b.ticks.empty(); }, 2000));
  const mtp::TickSample& last = b.ticks.back();
  EXPECT_NEAR(last.desired.x, 200.0, 1e-6);
  EXPECT_NEAR(last.desired.y, -100.0, 1e-6);
  EXPECT_NEAR(last.encoder[0], 200.0, 2.0);
  EXPECT_NEAR(last.encoder[1], -100.0, 2.0);

  // Ramped in the loop at its period: the commanded velocity (each axis at ≤ 400 µm/s, so the
  // diagonal at ≤ 400·√2) never spikes, the stage's velocity over 5 ms neither, and the drive stays
  // far below saturation (a raw 200 µm step drove 11.5 V).
  double maxStep = 0, maxVolt = 0, maxTrueV = 0;
  for (size_t i = 1; i < b.ticks.size(); ++i) {
    maxStep = std::max(maxStep, std::hypot(b.ticks[i].desired.x - b.ticks[i - 1].desired.x,
                                           b.ticks[i].desired.y - b.ticks[i - 1].desired.y));
    for (double v : b.ticks[i].voltage) maxVolt = std::max(maxVolt, std::abs(v));
    if (i >= 5 && b.ticks[i].tNs - b.ticks[i - 5].tNs == 5'000'000)  // five consecutive periods
      maxTrueV = std::max(
          maxTrueV,
          std::hypot(b.ticks[i].truth.x - b.ticks[i - 5].truth.x, b.ticks[i].truth.y - b.ticks[i - 5].truth.y) / 5e-3);
  }
  std::cout << "[ jog ] go to (200, -100) um at 400 um/s: max command step " << maxStep << " um/tick, stage "
            << maxTrueV << " um/s, max |u| " << maxVolt << " V\n";
  EXPECT_LE(maxStep, 400.0 * std::sqrt(2.0) * 1e-3 * (1 + 1e-9)) << "≤ the jog speed per 1 ms period";
  EXPECT_LE(maxTrueV, 400.0 * std::sqrt(2.0) * 1.1) << "no velocity spike on the stage";
  EXPECT_LT(maxVolt, 6.0);

  // A step past the travel from here is refused too.
  const mtp::Status step = w.jogDriver()->step(mtp::Axis::Y, -30000);
  ASSERT_FALSE(step.ok());
  EXPECT_NE(step.error().message.find("safety.travel_y_um"), std::string::npos) << step.error().message;

  // Start replaces the hold run; its record has the hold and the jogs.
  const QString holdFile = w.controller()->lastRunFile();
  ASSERT_TRUE(w.runPanel()->selectPath("line"));
  QString error;
  ASSERT_TRUE(w.startRun(&error)) << error.toStdString();
  EXPECT_FALSE(w.controller()->holdRun());
  ASSERT_TRUE(QTest::qWaitFor([&] { return w.statusWidget()->text().indexOf("hold (jog)") == -1; }, 5000))
      << w.statusWidget()->text().toStdString();
  const auto events = eventsOf(holdFile);
  EXPECT_TRUE(hasEvent(events, "hold"));
  EXPECT_TRUE(hasEvent(events, "jog", "go to X 200.00 µm, Y -100.00 µm"));
  EXPECT_TRUE(hasEvent(events, "jog_end", "at X 200.00 µm, Y -100.00 µm"));
  w.controller()->stop();
  ASSERT_TRUE(QTest::qWaitFor([&] { return !w.controller()->active(); }, 5000));
}

TEST(Jog, PausedRunRecordsPauseJogResumeAndTheReportAgreesWithTheGui) {
  Bench b;
  mtp::MainWindow& w = b.w;
  w.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&w));
  ASSERT_TRUE(w.runPanel()->selectPath("line"));
  QString error;
  ASSERT_TRUE(w.startRun(&error)) << error.toStdString();
  ASSERT_TRUE(QTest::qWaitFor([&] { return b.ticks.size() > 300; }, 10000));
  EXPECT_FALSE(w.jogPanel()->isEnabled()) << "no jog while the path moves";
  w.controller()->pause();
  ASSERT_TRUE(QTest::qWaitFor([&] { return w.controller()->progress().state == mtp::RunState::Paused; }, 5000));
  EXPECT_TRUE(w.jogPanel()->isEnabled());

  // A ramped 50 µm step of X from the paused command, then back to the path.
  const double before = w.controller()->lastDesired().x;
  const mtp::Status s = w.jogDriver()->step(mtp::Axis::X, 50.0);
  ASSERT_TRUE(s.ok()) << s.error().message;
  EXPECT_FALSE(w.controller()->holdRun()) << "a paused run takes the jog itself";
  ASSERT_TRUE(QTest::qWaitFor([&] { return !w.jogDriver()->moving(); }, 5000));
  QTest::qWait(100);
  EXPECT_NEAR(w.controller()->lastDesired().x, before + 50.0, 1e-6);
  w.controller()->resume();
  ASSERT_TRUE(QTest::qWaitFor([&] { return w.lastSummary().has_value(); }, 20000));

  const auto events = eventsOf(w.controller()->lastRunFile());
  EXPECT_TRUE(hasEvent(events, "pause"));
  EXPECT_TRUE(hasEvent(events, "jog", "step X 50.00 µm"));
  EXPECT_TRUE(hasEvent(events, "jog_end"));
  EXPECT_TRUE(hasEvent(events, "resume"));
  // Order: pause < jog < resume.
  auto at = [&](const std::string& kind) {
    return std::find_if(events.begin(), events.end(), [&](const mtp::EventRecord& e) { return e.kind == kind; });
  };
  EXPECT_LT(at("pause") - events.begin(), at("jog") - events.begin());
  EXPECT_LT(at("jog") - events.begin(), at("resume") - events.begin());

  // The GUI's summary (status bar) and the report's deviation rows are the one RunStatistics summary.
  auto reader = mtp::RunFileReader::open(w.controller()->lastRunFile().toStdString());
  ASSERT_TRUE(reader.ok());
  auto report = mtp::buildRunReport(reader.value());
  ASSERT_TRUE(report.ok()) << report.error().message;
  std::string reportMax, reportRms;
  for (const auto& sec : report.value().sections)
    for (const auto& t : sec.tables)
      for (const auto& row : t.rows) {
        if (row.size() < 2) continue;
        if (row[0] == "path deviation, max (run statistics)") reportMax = row[1];
        if (row[0] == "path deviation, RMS (run statistics)") reportRms = row[1];
      }
  ASSERT_FALSE(reportMax.empty()) << "the report states the run statistics";
  EXPECT_EQ(reportMax, mtp::formatFixed(w.lastSummary()->maxDevUm, 2));
  EXPECT_EQ(reportRms, mtp::formatFixed(w.lastSummary()->rmsDevUm, 2));
  EXPECT_TRUE(w.statusBar()->currentMessage().contains(QString::number(w.lastSummary()->maxDevUm, 'f', 2)))
      << w.statusBar()->currentMessage().toStdString();
  std::cout << "[ jog ] paused line run with a 50 um jog: GUI max dev " << w.lastSummary()->maxDevUm << " um, report "
            << reportMax << " um\n";
}
