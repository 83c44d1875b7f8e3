// The profile in use (issue 19, Operating): Accept in a calibration wizard writes to it (or asks
// where when it is the built-in one), File → Save profile keeps the gains, the profile is
// remembered across restarts (QSettings) and a calibration can be restored from the GUI.
#include <gtest/gtest.h>

#include <QAbstractButton>
#include <QApplication>
#include <QLabel>
#include <QSettings>
#include <QTemporaryDir>
#include <QTest>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>

#include "WizardTestSupport.h"
#include "mtp/io/ProfileFile.h"
#include "mtp/widgets/CalibrationWizard.h"
#include "mtp/widgets/EStopState.h"
#include "mtp/widgets/MainWindow.h"
#include "mtp/widgets/RunController.h"

namespace {

/// Runs the wizard to its results page and presses Accept.
void runToAccept(mtp::CalibrationWizard& w) {
  using mtp::testing_support::settle;
  w.show();
  settle(w);
  ASSERT_TRUE(mtp::testing_support::nextEnabled(w));
  w.next();
  settle(w);
  w.next();
  settle(w);
  ASSERT_EQ(w.currentId(), mtp::CalibrationWizard::ResultsPage);
  ASSERT_TRUE(w.report().has_value());
  ASSERT_FALSE(w.report()->profileValues.empty()) << "a result to accept";
  w.button(QWizard::FinishButton)->click();
  QApplication::processEvents();
  QString text;
  for (QLabel* l : w.currentPage()->findChildren<QLabel*>()) text += l->text() + "\n";
  ASSERT_TRUE(w.acceptedRecord().has_value()) << text.toStdString();
}

nlohmann::json readJson(const QString& file) {
  std::ifstream in(file.toStdString());
  return nlohmann::json::parse(in);
}

}  // namespace

TEST(ProfilePersistence, SaveKeepsGainsRestartRemembersAcceptWritesAndRestoreUndoes) {
  QTemporaryDir tmp;
  ASSERT_TRUE(tmp.isValid());
  // This test's own settings folder (the user's stay untouched).
  QSettings::setPath(QSettings::NativeFormat, QSettings::UserScope, tmp.filePath("settings"));
  QSettings().remove("profile/path");
  mtp::EStopState::application()->reset();
  const QString file = tmp.filePath("bench.json");

  {
    mtp::MainWindow w;
    EXPECT_FALSE(w.restoreLastProfile()) << "nothing remembered yet";
    EXPECT_TRUE(w.profilePath().isEmpty());
    // Gains applied in the GUI are saved with the profile.
    mtp::ControllerParams p = w.controller()->controller();
    p.x.kp = 0.123;
    p.theta.kp = 17.5;
    ASSERT_TRUE(w.controller()->setController(p).ok());
    const mtp::Status saved = w.saveProfileAs(file);
    ASSERT_TRUE(saved.ok()) << saved.error().message;
    EXPECT_EQ(w.profilePath(), file);
    const nlohmann::json doc = readJson(file);
    EXPECT_DOUBLE_EQ(doc["controller"]["x"]["kp"].get<double>(), 0.123);
    EXPECT_DOUBLE_EQ(doc["controller"]["theta"]["kp"].get<double>(), 17.5);

    // A file that cannot be written: a clear error naming it, the profile in use unchanged.
    const mtp::Status bad = w.saveProfileAs(tmp.filePath("no/such/folder/p.json"));
    ASSERT_FALSE(bad.ok());
    EXPECT_NE(bad.error().message.find("no/such/folder"), std::string::npos) << bad.error().message;
    EXPECT_EQ(w.profilePath(), file);
  }

  // "Restart": a new window takes the profile used last, gains included.
  mtp::MainWindow w;
  QString error;
  ASSERT_TRUE(w.restoreLastProfile(&error)) << error.toStdString();
  EXPECT_EQ(w.profilePath(), file);
  EXPECT_DOUBLE_EQ(w.controller()->controller().x.kp, 0.123);

  // Accept writes into the profile in use, which is reloaded (the status bar's calibration).
  std::unique_ptr<mtp::CalibrationWizard> wizard(w.openCalibration("magnification"));
  ASSERT_NE(wizard, nullptr);
  wizard->setAttribute(Qt::WA_DeleteOnClose, false);  // read after Accept closed it
  wizard->setRunDirectory(tmp.filePath("runs"));
  int asked = 0;
  wizard->setSaveAsChooser([&] {
    ++asked;
    return QString();
  });
  runToAccept(*wizard);
  EXPECT_EQ(asked, 0) << "a profile with a file is not asked for";
  ASSERT_TRUE(wizard->acceptedRecord().has_value());
  const std::string id = wizard->acceptedRecord()->id;
  EXPECT_EQ(w.setup().calibrations.active.at("magnification"), id);
  EXPECT_EQ(mtp::loadProfile(file.toStdString()).setup.calibrations.active.at("magnification"), id);
  EXPECT_DOUBLE_EQ(w.controller()->controller().x.kp, 0.123) << "the gains survive the reload";

  // Restore: the calibration is withdrawn in the file and in the window.
  const auto restored = w.restoreCalibration("magnification");
  ASSERT_TRUE(restored.ok()) << restored.error().message;
  EXPECT_EQ(restored.value().toStdString(), id);
  EXPECT_EQ(w.setup().calibrations.active.count("magnification"), 0u);
  const auto history = mtp::loadProfile(file.toStdString()).setup.calibrations.history;
  ASSERT_FALSE(history.empty());
  EXPECT_EQ(history.back().status, "withdrawn");
  EXPECT_FALSE(w.restoreCalibration("magnification").ok()) << "nothing active left to restore";

  // The remembered file is gone: said so, and the built-in profile stays.
  QSettings().setValue("profile/path", tmp.filePath("gone.json"));
  mtp::MainWindow fresh;
  EXPECT_FALSE(fresh.restoreLastProfile(&error));
  EXPECT_TRUE(error.contains("gone.json")) << error.toStdString();
  EXPECT_TRUE(fresh.profilePath().isEmpty());
  QSettings().remove("profile/path");
}

TEST(ProfilePersistence, AcceptOnTheBuiltInProfileSavesWhereTheOperatorChose) {
  QTemporaryDir tmp;
  QSettings::setPath(QSettings::NativeFormat, QSettings::UserScope, tmp.filePath("settings"));
  mtp::EStopState::application()->reset();
  mtp::MainWindow w;
  ASSERT_TRUE(w.profilePath().isEmpty());
  std::unique_ptr<mtp::CalibrationWizard> wizard(w.openCalibration("magnification"));
  ASSERT_NE(wizard, nullptr);
  wizard->setAttribute(Qt::WA_DeleteOnClose, false);  // read after Accept closed it
  wizard->setRunDirectory(tmp.filePath("runs"));
  const QString chosen = tmp.filePath("calibrated.json");
  wizard->setSaveAsChooser([&] { return chosen; });
  runToAccept(*wizard);
  ASSERT_TRUE(wizard->acceptedRecord().has_value());
  const std::string id = wizard->acceptedRecord()->id;
  EXPECT_EQ(w.profilePath(), chosen) << "the saved profile is the one in use";
  EXPECT_EQ(w.setup().calibrations.active.at("magnification"), id);
  EXPECT_EQ(QSettings().value("profile/path").toString(), chosen);
  QSettings().remove("profile/path");
}
