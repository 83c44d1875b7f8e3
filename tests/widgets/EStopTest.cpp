// One application-wide e-stop (issue 19, Safety): the main window's latch reaches the calibration
// wizards (preflight, measurement), F1 engages it from every window — wizards and modal dialogs
// included — and Esc keeps its usual job (closes popups, cancels dialogs and wizards) without latching.
#include <gtest/gtest.h>

#include <unistd.h>

#include <QAbstractButton>
#include <QApplication>
#include <QComboBox>
#include <QDir>
#include <QMessageBox>
#include <QPushButton>
#include <QTest>
#include <QTimer>
#include <chrono>
#include <filesystem>
#include <thread>

#include "WizardTestSupport.h"
#include "mtp/widgets/CalibrationWizard.h"
#include "mtp/widgets/CameraDialog.h"
#include "mtp/widgets/EStopBanner.h"
#include "mtp/widgets/EStopState.h"
#include "mtp/widgets/MainWindow.h"
#include "mtp/widgets/RunController.h"
#include "mtp/widgets/RunPanel.h"
#include "mtp/widgets/RunStatusWidget.h"
#include "mtp/widgets/WorkbenchErrc.h"

using namespace mtp;

namespace {

/// Resets the application's latch before and after each test (it is shared by the whole process).
class EStop : public ::testing::Test {
 protected:
  void SetUp() override { EStopState::application()->reset(); }
  void TearDown() override { EStopState::application()->reset(); }
};

QString runDir(const std::string& test) {
  const auto d = std::filesystem::temp_directory_path() / ("mtp-estop-runs-" + std::to_string(::getpid()) + "-" + test);
  std::error_code ec;
  std::filesystem::remove_all(d, ec);
  return QString::fromStdString(d.string());
}

using testing_support::nextEnabled;
using testing_support::settle;

CalibrationSettings quick() {
  CalibrationSettings s;
  s.frames = 8;
  s.repeats = 1;
  s.angles = 4;
  return s;
}

}  // namespace

TEST_F(EStop, MainWindowLatchFailsTheWizardPreflightUntilReset) {
  MainWindow main;
  main.show();
  main.controller()->eStop();  // the main window's E-STOP
  ASSERT_TRUE(main.controller()->eStopLatched());

  const QString dir = runDir("preflight");
  std::unique_ptr<CalibrationWizard> w(CalibrationWizard::simulated("friction", main.setup(), {}, {}, quick()));
  w->setRunDirectory(dir);
  w->show();
  settle(*w);
  EXPECT_TRUE(w->rig().eStopEngaged()) << "the wizard's rig follows the application's latch";
  EXPECT_EQ(w->stepState(CalibrationWizard::PreflightPage), CalibrationStepState::Failed);
  EXPECT_FALSE(nextEnabled(*w)) << "Next must not run the ramps while the e-stop is latched";
  EXPECT_FALSE(w->eStopBanner()->statusText().isEmpty()) << "the wizard shows the latch";

  // Reset from the wizard's own button: every window follows, the preflight passes again.
  auto* reset = w->findChild<QPushButton*>("eStopBannerReset");
  ASSERT_NE(reset, nullptr);
  ASSERT_TRUE(reset->isEnabled());
  reset->click();
  settle(*w);
  EXPECT_FALSE(main.controller()->eStopLatched());
  EXPECT_FALSE(w->rig().eStopEngaged());
  EXPECT_EQ(w->stepState(CalibrationWizard::PreflightPage), CalibrationStepState::Done);
  EXPECT_TRUE(nextEnabled(*w));
  w.reset();
  QDir(dir).removeRecursively();
}

TEST_F(EStop, F1InAWizardStopsItsMeasurementAndLatchesEveryWindow) {
  MainWindow main;
  main.show();
  CalibrationSettings many;
  many.repeats = 200;  // long enough that the e-stop lands mid-measurement
  const QString dir = runDir("measure");
  std::unique_ptr<CalibrationWizard> w(CalibrationWizard::simulated("friction", main.setup(), {}, {}, many));
  w->setRunDirectory(dir);
  w->show();
  settle(*w);
  ASSERT_TRUE(nextEnabled(*w));
  w->next();
  ASSERT_TRUE(w->busy());
  std::this_thread::sleep_for(std::chrono::milliseconds(30));
  QTest::keyClick(w.get(), Qt::Key_F1);
  EXPECT_TRUE(EStopState::application()->latched());
  EXPECT_TRUE(main.controller()->eStopLatched());
  EXPECT_TRUE(w->rig().eStopEngaged());
  settle(*w);
  EXPECT_FALSE(w->busy());
  EXPECT_EQ(w->stepState(CalibrationWizard::MeasurePage), CalibrationStepState::Failed);
  w->rig().tick();
  EXPECT_EQ(w->simulation()->plant().axisX().appliedVolts(), 0.0);
  EXPECT_EQ(w->simulation()->plant().axisY().appliedVolts(), 0.0);
  // The main window shows it and refuses to move the stage.
  EXPECT_TRUE(main.statusWidget()->text().contains("E-STOP LATCHED")) << main.statusWidget()->text().toStdString();
  EXPECT_TRUE(main.windowTitle().contains("E-STOP"));
  QString error;
  EXPECT_FALSE(main.startRun(&error));
  EXPECT_TRUE(error.contains("e-stop")) << error.toStdString();
  const Status jog = main.controller()->jog(Axis::X, 1.0);
  ASSERT_FALSE(jog.ok());
  EXPECT_EQ(jog.error().code, WorkbenchErrc::EStopLatched);
  w.reset();
  QDir(dir).removeRecursively();
}

TEST_F(EStop, F1WorksInsideAModalDialog) {
  MainWindow main;
  main.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&main));
  bool sawModal = false;
  QTimer::singleShot(50, [&] {
    QWidget* modal = QApplication::activeModalWidget();
    sawModal = modal != nullptr;
    if (modal) {
      QTest::keyClick(modal, Qt::Key_F1);
      modal->close();
    }
  });
  QMessageBox::information(&main, "modal", "a modal dialog shadows the main window");
  EXPECT_TRUE(sawModal);
  EXPECT_TRUE(main.controller()->eStopLatched()) << "F1 must reach the latch through a modal dialog";
}

TEST_F(EStop, EscClosesPopupsAndCancelsDialogsWithoutLatching) {
  MainWindow main;
  main.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&main));
  auto* combo = main.runPanel()->findChild<QComboBox*>("pathCombo");
  ASSERT_NE(combo, nullptr);
  combo->showPopup();
  QApplication::processEvents();
  QWidget* popup = QApplication::activePopupWidget();
  ASSERT_NE(popup, nullptr);
  QTest::keyClick(popup, Qt::Key_Escape);
  QApplication::processEvents();
  EXPECT_EQ(QApplication::activePopupWidget(), nullptr) << "Esc closes the drop-down";
  EXPECT_FALSE(main.controller()->eStopLatched()) << "closing a popup never latches";
  QTest::keyClick(&main, Qt::Key_Escape);
  EXPECT_FALSE(main.controller()->eStopLatched());

  // Esc cancels a wizard and a dialog.
  const QString dir = runDir("esc");
  std::unique_ptr<CalibrationWizard> w(CalibrationWizard::simulated("magnification", main.setup(), {}, {}, quick()));
  w->setRunDirectory(dir);
  w->show();
  settle(*w);
  QTest::keyClick(w.get(), Qt::Key_Escape);
  settle(*w);
  EXPECT_EQ(w->result(), QDialog::Rejected);
  EXPECT_FALSE(w->isVisible());
  EXPECT_FALSE(main.controller()->eStopLatched());
  CameraDialog* d = main.openCameraDialog();
  QApplication::processEvents();
  QTest::keyClick(d, Qt::Key_Escape);
  QApplication::processEvents();
  EXPECT_FALSE(d->isVisible());
  EXPECT_FALSE(main.controller()->eStopLatched());
  // The run panel's button names the key.
  auto* button = main.runPanel()->findChild<QPushButton*>("eStopButton");
  ASSERT_NE(button, nullptr);
  EXPECT_EQ(button->text(), "E-STOP (F1)");
  w.reset();
  QDir(dir).removeRecursively();
}

TEST_F(EStop, CameraDialogCarriesTheControl) {
  MainWindow main;
  CameraDialog* d = main.openCameraDialog();
  auto* eStop = d->findChild<QPushButton*>("eStopBannerButton");
  ASSERT_NE(eStop, nullptr);
  eStop->click();
  EXPECT_TRUE(main.controller()->eStopLatched());
  auto* banner = d->findChild<EStopBanner*>("eStopBanner");
  ASSERT_NE(banner, nullptr);
  EXPECT_TRUE(banner->statusText().contains("LATCHED"));
  d->close();
}
