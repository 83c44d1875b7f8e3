// The calibration wizards offscreen on the simulation: each runs to Accept, Cancel mid-way leaves
// the stage stopped, Back/Next restarts cleanly. With MTP_SCREENSHOT_DIR set, each wizard's
// results page is saved as a PNG (run under xvfb-run with QT_QPA_PLATFORM=xcb for real screenshots).
#include <gtest/gtest.h>

#include <QAbstractButton>
#include <QApplication>
#include <QDir>
#include <QPixmap>
#include <chrono>
#include <thread>

#include "mtp/widgets/CalibrationWizard.h"

using namespace mtp;

namespace {

CalibrationSettings quick() {
  CalibrationSettings s;
  s.frames = 8;
  s.repeats = 1;
  s.angles = 4;
  s.crossCheck = true;
  return s;
}

void settle(CalibrationWizard& w) {
  for (int i = 0; i < 3; ++i) {
    QApplication::processEvents();
    w.waitIdle();
  }
  QApplication::processEvents();
}

bool nextEnabled(CalibrationWizard& w) {
  QAbstractButton* b = w.button(QWizard::NextButton);
  return b && b->isEnabled();
}

void screenshot(CalibrationWizard& w, const std::string& name) {
  const QByteArray dir = qgetenv("MTP_SCREENSHOT_DIR");
  if (dir.isEmpty()) return;
  QDir().mkpath(QString::fromUtf8(dir));
  w.resize(1100, 760);
  QApplication::processEvents();
  w.grab().save(QString::fromUtf8(dir) + "/" + QString::fromStdString(name) + ".png");
}

}  // namespace

TEST(CalibrationWizard, EachWizardRunsToAcceptOnTheSimulation) {
  for (const std::string kind : {"camera_target", "magnification", "friction", "sysid", "coaxial"}) {
    SimulationTruth truth;
    truth.invMagnification = 7.9;
    truth.friction = kind != "sysid";
    truth.rotationAxisOffsetPx = {3.0, -2.0};
    std::unique_ptr<CalibrationWizard> w(CalibrationWizard::simulated(kind, defaultSetup(), truth, {}, quick()));
    w->show();
    settle(*w);
    ASSERT_EQ(w->currentId(), CalibrationWizard::PreflightPage) << kind;
    EXPECT_EQ(w->stepState(CalibrationWizard::PreflightPage), CalibrationStepState::Done) << kind;
    ASSERT_TRUE(nextEnabled(*w)) << kind << ": preflight must pass on the simulation";
    w->next();
    EXPECT_EQ(w->stepState(CalibrationWizard::MeasurePage), CalibrationStepState::Running) << kind;
    settle(*w);
    ASSERT_EQ(w->stepState(CalibrationWizard::MeasurePage), CalibrationStepState::Done) << kind;
    w->next();
    settle(*w);
    ASSERT_EQ(w->currentId(), CalibrationWizard::ResultsPage) << kind;
    ASSERT_TRUE(w->report().has_value());
    EXPECT_FALSE(w->report()->summary.empty());
    EXPECT_FALSE(w->report()->plots.empty());
    screenshot(*w, "wizard-" + kind);
    w->button(QWizard::FinishButton)->click();  // Accept
    QApplication::processEvents();
    EXPECT_EQ(w->stepState(CalibrationWizard::ResultsPage), CalibrationStepState::Done) << kind;
    EXPECT_EQ(w->result(), QDialog::Accepted) << kind;
    ASSERT_TRUE(w->acceptedRecord().has_value()) << kind;
    EXPECT_EQ(activeCalibration(w->profileDocument(), kind)->id, w->acceptedRecord()->id) << kind;
  }
}

TEST(CalibrationWizard, CancelMidMeasurementLeavesTheStageStopped) {
  CalibrationSettings many;
  many.repeats = 200;  // ~40× the default run, so Cancel lands mid-measurement even on an idle machine
  std::unique_ptr<CalibrationWizard> w(CalibrationWizard::simulated("friction", defaultSetup(), {}, {}, many));
  w->show();
  settle(*w);
  ASSERT_TRUE(nextEnabled(*w));
  w->next();
  ASSERT_TRUE(w->busy());
  std::this_thread::sleep_for(std::chrono::milliseconds(30));  // let the ramps start (any point works)
  w->button(QWizard::CancelButton)->click();
  QApplication::processEvents();
  EXPECT_FALSE(w->busy());
  EXPECT_EQ(w->result(), QDialog::Rejected);
  EXPECT_EQ(w->stepState(CalibrationWizard::MeasurePage), CalibrationStepState::Failed);
  w->rig().tick();  // the plant applies what the drive holds
  EXPECT_EQ(w->simulation()->plant().axisX().appliedVolts(), 0.0);
  EXPECT_EQ(w->simulation()->plant().axisY().appliedVolts(), 0.0);
  EXPECT_FALSE(w->acceptedRecord().has_value());
}

TEST(CalibrationWizard, BackAndRetryRestartCleanly) {
  std::unique_ptr<CalibrationWizard> w(CalibrationWizard::simulated("magnification", defaultSetup(), {}, {}, quick()));
  w->show();
  settle(*w);
  w->next();
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  w->back();  // leaves the running measurement: stopped and reset, preflight again
  settle(*w);
  EXPECT_EQ(w->currentId(), CalibrationWizard::PreflightPage);
  EXPECT_EQ(w->stepState(CalibrationWizard::MeasurePage), CalibrationStepState::ToDo);
  ASSERT_TRUE(nextEnabled(*w));
  w->next();
  settle(*w);
  ASSERT_EQ(w->stepState(CalibrationWizard::MeasurePage), CalibrationStepState::Done);
  w->next();
  settle(*w);
  ASSERT_EQ(w->currentId(), CalibrationWizard::ResultsPage);
  w->button(QWizard::CustomButton1)->click();  // Retry: measures again
  EXPECT_EQ(w->currentId(), CalibrationWizard::MeasurePage);
  settle(*w);
  EXPECT_EQ(w->stepState(CalibrationWizard::MeasurePage), CalibrationStepState::Done);
  w->next();
  settle(*w);
  ASSERT_TRUE(w->report().has_value());
  EXPECT_NEAR(w->report()->result["inv_magnification"].get<double>() / 7.6641, 1.0, 2e-3);
}
