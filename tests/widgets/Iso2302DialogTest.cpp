// Calibration → ISO 230-2 positioning test… (issue 19, Reports): the whole procedure from the GUI on
// the simulated bench (real-time loop of the RunController, model vision): progress through the
// cycle, a run file of kind iso230_2 whose report has the quantities, Stop test and the
// application's e-stop stop the stage and end the test, a latched e-stop refuses Start.
#include <gtest/gtest.h>

#include <QComboBox>
#include <QFile>
#include <QPushButton>
#include <QTemporaryDir>
#include <QTest>
#include <cmath>

#include "mtp/io/RunFileReader.h"
#include "mtp/widgets/EStopState.h"
#include "mtp/widgets/Iso2302Dialog.h"
#include "mtp/widgets/MainWindow.h"
#include "mtp/widgets/RunController.h"
#include "mtp/widgets/RunPanel.h"

namespace {

struct Bench {
  QTemporaryDir runs;
  mtp::MainWindow w;
  Bench() {
    mtp::EStopState::application()->reset();
    w.controller()->setRunDirectory(runs.path());
    auto* vision = w.runPanel()->findChild<QComboBox*>("visionCombo");
    vision->setCurrentIndex(vision->findData(int(mtp::VisionMode::Model)));
  }
};

mtp::Iso2302Plan shortPlan() {
  mtp::Iso2302Plan p;
  p.axis = 0;
  p.targetsUm = {0, 300};
  p.repeats = 2;
  p.dwellS = 0.3;
  p.speedUmS = 1000;
  p.overrunUm = 50;
  return p;
}

std::string kindOf(const QString& file) {
  auto r = mtp::RunFileReader::open(file.toStdString());
  return r.ok() ? r.value().provenance().kind : "unreadable: " + r.error().message;
}

}  // namespace

TEST(Iso2302Dialog, RunsTheWholeTestRecordsItAndExportsItsReport) {
  Bench b;
  b.w.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&b.w));
  mtp::Iso2302Dialog* d = b.w.openIso2302Test();
  ASSERT_NE(d, nullptr);
  d->setPlan(shortPlan());
  auto plan = d->plan();
  ASSERT_TRUE(plan.ok());
  EXPECT_EQ(plan->targetsUm, (std::vector<double>{0, 300}));

  auto* start = d->findChild<QPushButton*>("isoStart");
  ASSERT_NE(start, nullptr);
  QTest::mouseClick(start, Qt::LeftButton);
  ASSERT_TRUE(d->running()) << "Start runs the test";
  EXPECT_FALSE(start->isEnabled());
  EXPECT_TRUE(d->findChild<QPushButton*>("isoStop")->isEnabled());
  EXPECT_EQ(d->progress().stops, 12u);

  // Progress through the cycle, seen on the GUI thread while the loop runs on its own.
  ASSERT_TRUE(QTest::qWaitFor([&] { return d->progress().reached >= 7; }, 30000)) << d->progressText().toStdString();
  EXPECT_TRUE(d->running());
  EXPECT_NE(d->progressText().indexOf("cycle 2 of 2"), -1) << d->progressText().toStdString();
  ASSERT_TRUE(QTest::qWaitFor([&] { return !d->running(); }, 60000));
  ASSERT_TRUE(d->outcome().has_value());
  const mtp::Iso2302Outcome& o = *d->outcome();
  ASSERT_TRUE(o.ok) << o.error;
  EXPECT_EQ(d->progress().reached, 12u);
  EXPECT_NE(d->progressText().indexOf("done"), -1) << d->progressText().toStdString();
  EXPECT_NE(d->resultText().indexOf("A = "), -1) << d->resultText().toStdString();
  EXPECT_EQ(o.vision.up[1].size(), 2u);
  EXPECT_EQ(o.vision.down[0].size(), 2u);
  EXPECT_NEAR(o.visionResult.a.value, o.truthResult.a.value,
              std::hypot(o.visionResult.a.expandedUm, o.truthResult.a.expandedUm));
  std::cout << "[ iso230 gui ] A vision " << o.visionResult.a.value << " ± " << o.visionResult.a.expandedUm
            << " um, truth " << o.truthResult.a.value << " um, R " << o.visionResult.r.value << " um\n";

  // The run file is the ISO 230-2 test with its results; its report exports.
  ASSERT_FALSE(d->runFile().isEmpty());
  EXPECT_EQ(d->runFile(), b.w.controller()->lastRunFile());
  EXPECT_EQ(kindOf(d->runFile()), "iso230_2");
  auto reader = mtp::RunFileReader::open(d->runFile().toStdString());
  ASSERT_TRUE(reader.ok());
  EXPECT_TRUE(reader.value().provenance().parameters.at("iso230_2").contains("result_vision"));
  EXPECT_TRUE(d->findChild<QPushButton*>("isoExport")->isEnabled());
  const QString html = b.runs.path() + "/iso.html";
  const mtp::Status ex = d->exportReport(html);
  ASSERT_TRUE(ex.ok()) << ex.error().message;
  QFile f(html);
  ASSERT_TRUE(f.open(QIODevice::ReadOnly));
  const QString page = QString::fromUtf8(f.readAll());
  EXPECT_NE(page.indexOf("ISO 230-2 bidirectional positioning test, axis X"), -1);
  EXPECT_NE(page.indexOf("U (k = 2) [µm]"), -1);
  EXPECT_FALSE(d->exportReport(b.runs.path() + "/iso.txt").ok()) << "only .pdf / .html";
  d->close();
}

TEST(Iso2302Dialog, StopTestAndTheEStopEndTheTestAndALatchedEStopRefusesStart) {
  Bench b;
  mtp::Iso2302Dialog* d = b.w.openIso2302Test();
  ASSERT_NE(d, nullptr);
  d->setPlan(shortPlan());
  auto* start = d->findChild<QPushButton*>("isoStart");

  // Latched: Start is refused (button and call), nothing runs.
  mtp::EStopState::application()->engage("test");
  EXPECT_FALSE(start->isEnabled());
  const mtp::Status refused = d->startTest();
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.error().message.find("e-stop"), std::string::npos) << refused.error().message;
  EXPECT_FALSE(d->running());
  mtp::EStopState::application()->reset();
  EXPECT_TRUE(start->isEnabled());

  // Stop test: the run stops at once, the record closes, the test has no result.
  ASSERT_TRUE(d->startTest().ok());
  ASSERT_TRUE(QTest::qWaitFor([&] { return d->progress().reached >= 2; }, 20000));
  d->stopTest();
  ASSERT_TRUE(QTest::qWaitFor([&] { return !d->running(); }, 5000));
  ASSERT_TRUE(d->outcome().has_value());
  EXPECT_FALSE(d->outcome()->ok);
  EXPECT_NE(d->outcome()->error.find("was not reached"), std::string::npos) << d->outcome()->error;
  EXPECT_EQ(b.w.controller()->progress().state, mtp::RunState::Stopped);
  EXPECT_EQ(kindOf(d->runFile()), "iso230_2");
  const QString stoppedFile = d->runFile();

  // The application's e-stop (F1 anywhere, the banner here) ends a running test: drive zero.
  ASSERT_TRUE(d->startTest().ok());
  EXPECT_NE(d->runFile(), stoppedFile) << "every test its own run file";
  ASSERT_TRUE(QTest::qWaitFor([&] { return d->progress().reached >= 2; }, 20000));
  mtp::EStopState::application()->engage("test");
  ASSERT_TRUE(QTest::qWaitFor([&] { return !d->running(); }, 5000));
  ASSERT_TRUE(d->outcome().has_value());
  EXPECT_FALSE(d->outcome()->ok);
  EXPECT_NE(d->outcome()->error.find("e_stop"), std::string::npos) << d->outcome()->error;
  std::vector<mtp::TickSample> after;
  QObject::connect(b.w.controller(), &mtp::RunController::ticksDrained,
                   [&](const std::vector<mtp::TickSample>& t) { after.insert(after.end(), t.begin(), t.end()); });
  ASSERT_TRUE(QTest::qWaitFor([&] { return after.size() > 50; }, 3000)) << "the latched loop keeps ticking";
  for (const mtp::TickSample& t : after) EXPECT_EQ(t.voltage[0], 0.0) << "drive zero while latched";
  EXPECT_FALSE(start->isEnabled());
  mtp::EStopState::application()->reset();
  d->close();
}
