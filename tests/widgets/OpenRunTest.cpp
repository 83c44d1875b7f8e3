// File → Open run (issue 19, Operating): a recorded .mtprun is read off the GUI thread and shown in
// the plots; a file that is not a run says why. Help → Keyboard shortcuts and About name the keys,
// the version and the commit.
#include <gtest/gtest.h>

#include <QComboBox>
#include <QFile>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTest>
#include <cmath>

#include "mtp/GitHash.h"
#include "mtp/widgets/EStopState.h"
#include "mtp/widgets/MainWindow.h"
#include "mtp/widgets/PathPlot.h"
#include "mtp/widgets/RecordedRun.h"
#include "mtp/widgets/RunController.h"
#include "mtp/widgets/RunFileLoader.h"
#include "mtp/widgets/RunPanel.h"
#include "mtp/widgets/TimePlot.h"

TEST(OpenRun, ARecordedRunIsReadOffTheGuiThreadAndShownInThePlots) {
  QTemporaryDir runs;
  mtp::EStopState::application()->reset();
  QString file;
  {
    // Record a run with the workbench itself.
    mtp::MainWindow rec;
    rec.controller()->setRunDirectory(runs.path());
    auto* vision = rec.runPanel()->findChild<QComboBox*>("visionCombo");
    vision->setCurrentIndex(vision->findData(int(mtp::VisionMode::Model)));
    ASSERT_TRUE(rec.runPanel()->selectPath("line"));
    QString error;
    ASSERT_TRUE(rec.startRun(&error)) << error.toStdString();
    ASSERT_TRUE(QTest::qWaitFor([&] { return rec.lastSummary().has_value(); }, 20000));
    file = rec.controller()->lastRunFile();
  }
  ASSERT_TRUE(QFile::exists(file));

  // The pure read: decimated to 100 Hz, the line's end at (2000, 1000) µm.
  const auto read = mtp::RunFileLoader::read(file);
  ASSERT_TRUE(read.ok()) << read.error().message;
  const mtp::RecordedRun& run = read.value();
  EXPECT_EQ(run.pathName, "line");
  EXPECT_TRUE(run.truth);
  ASSERT_GT(run.samples.size(), 100u);
  EXPECT_NEAR(run.samples.size(), run.durationS / mtp::RecordedRun::kStepS, 0.05 * run.samples.size() + 2);
  EXPECT_NEAR(run.samples.back().desiredXUm, 2000.0, 1.0);
  EXPECT_NEAR(run.samples.back().xUm, 2000.0, 5.0);
  EXPECT_TRUE(std::isfinite(run.samples.back().predictorErrorXUm));

  // In the window: loaded asynchronously, then in the four plots.
  mtp::MainWindow w;
  w.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&w));
  QSignalSpy loaded(w.runLoader(), &mtp::RunFileLoader::loaded);
  const int idlePoints = w.pathPlot()->pointCount();  // the run panel's desired path
  w.openRun(file);
  EXPECT_EQ(w.pathPlot()->pointCount(), idlePoints) << "openRun returns before the file is read";
  EXPECT_TRUE(w.reviewedRun().isEmpty());
  ASSERT_TRUE(QTest::qWaitFor([&] { return loaded.count() == 1; }, 10000));
  EXPECT_EQ(w.reviewedRun(), file);
  // Desired path and actual positions: one point each per decimated sample.
  EXPECT_GE(w.pathPlot()->pointCount(), 2 * static_cast<int>(run.samples.size()) - 2);
  EXPECT_GT(w.pathPlot()->desiredCount(), 1);
  EXPECT_GT(w.velocityPlot()->pointCount(), 0);
  EXPECT_GT(w.predictorPlot()->pointCount(), 0);
  EXPECT_GT(w.voltagePlot()->pointCount(), 0);

  // Not a run file: said so, naming the file; the plots keep the review.
  QFile junk(runs.filePath("junk.mtprun"));
  ASSERT_TRUE(junk.open(QIODevice::WriteOnly));
  junk.write("not a database");
  junk.close();
  QSignalSpy failed(w.runLoader(), &mtp::RunFileLoader::failed);
  w.openRun(junk.fileName());
  ASSERT_TRUE(QTest::qWaitFor([&] { return failed.count() == 1; }, 10000));
  EXPECT_TRUE(failed.first().at(1).toString().contains("junk.mtprun")) << failed.first().at(1).toString().toStdString();
  EXPECT_EQ(w.reviewedRun(), file);
}

TEST(Help, ShortcutsAndAboutNameTheKeysVersionAndCommit) {
  const QString keys = mtp::MainWindow::keyboardShortcutsText();
  for (const char* k : {"F1", "Esc", "Ctrl+O", "Ctrl+S", "Ctrl+Shift+S", "Page Up", "Space"})
    EXPECT_TRUE(keys.contains(k)) << k << " in\n" << keys.toStdString();
  for (const QString& line : keys.split('\n')) EXPECT_FALSE(line.startsWith('\t')) << "a line without its key";
  EXPECT_TRUE(keys.contains("open a recorded run"));
  const QString about = mtp::MainWindow::aboutText();
  EXPECT_TRUE(about.contains(QStringLiteral(MTP_VERSION)));
  EXPECT_TRUE(about.contains(QStringLiteral(MTP_GIT_HASH)));
  EXPECT_FALSE(QStringLiteral(MTP_GIT_HASH).isEmpty());
}
