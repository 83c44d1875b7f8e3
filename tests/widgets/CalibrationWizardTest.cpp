// The calibration wizards offscreen on the simulation: each runs to Accept, Cancel mid-way leaves
// the stage stopped, Back/Next restarts cleanly. With MTP_SCREENSHOT_DIR set, each wizard's
// results page is saved as a PNG (run under xvfb-run with QT_QPA_PLATFORM=xcb for real screenshots).
// Every session is recorded into a run file (tests use a run folder unique per process).
#include <gtest/gtest.h>

#include <unistd.h>

#include <QAbstractButton>
#include <QApplication>
#include <QDir>
#include <QDoubleSpinBox>
#include <QFile>
#include <QFileInfo>
#include <QLabel>
#include <QLineEdit>
#include <QPixmap>
#include <QStandardPaths>
#include <QTest>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <thread>

#include "WizardTestSupport.h"
#include "mtp/io/ProfileFile.h"
#include "mtp/io/RunFileReader.h"
#include "mtp/widgets/CalibrationWizard.h"
#include "mtp/widgets/WorkbenchErrc.h"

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

/// A run folder of this test process (ctest runs test binaries in parallel); removed by the caller.
QString runDir(const std::string& test) {
  const auto d =
      std::filesystem::temp_directory_path() / ("mtp-wizard-runs-" + std::to_string(::getpid()) + "-" + test);
  std::error_code ec;
  std::filesystem::remove_all(d, ec);
  return QString::fromStdString(d.string());
}

/// The wizard on the simulation, recording into `dir`.
std::unique_ptr<CalibrationWizard> simulated(const std::string& kind, const QString& dir, const SimulationTruth& truth,
                                             const CalibrationSettings& settings) {
  std::unique_ptr<CalibrationWizard> w(CalibrationWizard::simulated(kind, defaultSetup(), truth, {}, settings));
  w->setRunDirectory(dir);
  // The built-in profile: Accept asks where to save the calibrated profile (here: into `dir`).
  w->setSaveAsChooser([dir, kind] { return dir + "/profile-" + QString::fromStdString(kind) + ".json"; });
  return w;
}

/// Text of every label of the wizard's current page.
QString pageText(CalibrationWizard& w) {
  QString t;
  for (QLabel* l : w.currentPage()->findChildren<QLabel*>()) t += l->text() + "\n";
  return t;
}

using testing_support::nextEnabled;
using testing_support::settle;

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
  const QString dir = runDir("accept");
  for (const std::string kind : {"camera_target", "magnification", "friction", "sysid", "coaxial"}) {
    SimulationTruth truth;
    truth.invMagnification = 7.9;
    truth.friction = kind != "sysid";
    truth.rotationAxisOffsetPx = {3.0, -2.0};
    std::unique_ptr<CalibrationWizard> w = simulated(kind, dir, truth, quick());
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
    EXPECT_TRUE(QFileInfo::exists(w->lastRunFile())) << kind;
    if (!w->report()->profileValues.empty()) {
      // Never "accepted" and thrown away: the profile file holds the record as the active one.
      ASSERT_FALSE(w->profilePath().isEmpty()) << kind;
      const LoadedProfile saved = loadProfile(w->profilePath().toStdString());
      EXPECT_EQ(saved.setup.calibrations.active.at(kind), w->acceptedRecord()->id) << kind;
    }
  }
  EXPECT_EQ(QDir(dir).entryList({"*.mtprun"}, QDir::Files).size(), 5) << "one run file per session";
  QDir(dir).removeRecursively();
}

TEST(CalibrationWizard, AcceptOnTheBuiltInProfileAsksWhereToSaveAndNeverDropsTheResult) {
  const QString dir = runDir("builtin");
  SimulationTruth truth;
  truth.invMagnification = 7.9;
  std::unique_ptr<CalibrationWizard> w = simulated("magnification", dir, truth, quick());
  QString answer;  // first: the operator cancels the file dialog
  int asked = 0;
  w->setSaveAsChooser([&] {
    ++asked;
    return answer;
  });
  w->show();
  settle(*w);
  w->next();
  settle(*w);
  w->next();
  settle(*w);
  ASSERT_EQ(w->currentId(), CalibrationWizard::ResultsPage);
  ASSERT_FALSE(w->report()->profileValues.empty());
  w->button(QWizard::FinishButton)->click();
  QApplication::processEvents();
  EXPECT_EQ(asked, 1);
  EXPECT_FALSE(w->acceptedRecord().has_value()) << "nothing accepted without a file";
  EXPECT_TRUE(w->isVisible()) << "the wizard stays open with its result";
  EXPECT_TRUE(pageText(*w).contains("Not saved")) << pageText(*w).toStdString();

  answer = dir + "/calibrated.json";
  QDir().mkpath(dir);
  w->button(QWizard::FinishButton)->click();
  QApplication::processEvents();
  EXPECT_EQ(asked, 2);
  ASSERT_TRUE(w->acceptedRecord().has_value());
  EXPECT_EQ(w->result(), QDialog::Accepted);
  EXPECT_EQ(w->profilePath(), answer);
  const LoadedProfile saved = loadProfile(answer.toStdString());
  EXPECT_EQ(saved.setup.calibrations.active.at("magnification"), w->acceptedRecord()->id);
  QDir(dir).removeRecursively();
}

TEST(CalibrationWizard, CancelMidMeasurementLeavesTheStageStopped) {
  CalibrationSettings many;
  many.repeats = 200;  // ~40× the default run, so Cancel lands mid-measurement even on an idle machine
  const QString dir = runDir("cancel");
  std::unique_ptr<CalibrationWizard> w = simulated("friction", dir, {}, many);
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
  // The cancelled session is recorded too: status aborted, with the reason.
  auto run = RunFileReader::open(w->lastRunFile().toStdString());
  ASSERT_TRUE(run.ok()) << "'" << w->lastRunFile().toStdString() << "': " << run.error().message;
  EXPECT_EQ(run->summary().status, RunStatus::Aborted);
  EXPECT_NE(run->summary().reason.find("cancelled"), std::string::npos) << run->summary().reason;
  EXPECT_EQ(run->summary().path_name, "friction");
  w.reset();
  QDir(dir).removeRecursively();
}

TEST(CalibrationWizard, BackAndRetryRestartCleanly) {
  const QString dir = runDir("retry");
  std::unique_ptr<CalibrationWizard> w = simulated("magnification", dir, {}, quick());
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
  // Three sessions (the one left by Back, the first measurement, the Retry), three run files.
  EXPECT_EQ(QDir(dir).entryList({"*.mtprun"}, QDir::Files).size(), 3);
  w.reset();
  QDir(dir).removeRecursively();
}

TEST(CalibrationWizard, RecordsTheSessionAndSaysWhere) {
  const QString dir = runDir("record");
  {
    std::unique_ptr<CalibrationWizard> w(CalibrationWizard::simulated("friction", defaultSetup(), {}, {}, quick()));
    EXPECT_EQ(w->runDirectory(), QStandardPaths::writableLocation(QStandardPaths::AppDataLocation) + "/runs")
        << "default: as GUI runs";
  }
  SimulationTruth truth;
  truth.breakawayV = 1.4;
  std::unique_ptr<CalibrationWizard> w = simulated("friction", dir, truth, quick());
  w->show();
  settle(*w);
  w->next();
  settle(*w);
  ASSERT_EQ(w->stepState(CalibrationWizard::MeasurePage), CalibrationStepState::Done);
  w->next();
  settle(*w);
  ASSERT_EQ(w->currentId(), CalibrationWizard::ResultsPage);
  const QString file = w->lastRunFile();
  ASSERT_FALSE(file.isEmpty());
  EXPECT_TRUE(file.startsWith(dir + "/calibration-friction-")) << file.toStdString();
  EXPECT_TRUE(pageText(*w).contains("Session recorded in " + file)) << pageText(*w).toStdString();

  auto run = RunFileReader::open(file.toStdString());
  ASSERT_TRUE(run.ok()) << run.error().message;
  EXPECT_EQ(run->summary().kind, "calibration");
  EXPECT_EQ(run->summary().path_name, "friction");
  EXPECT_EQ(run->summary().status, RunStatus::Success);
  const RunProvenance& p = run->provenance();
  EXPECT_TRUE(p.simulated);
  EXPECT_EQ(p.parameters["source"], "wizard");
  EXPECT_EQ(p.parameters["settings"]["repeats"], 1);
  ASSERT_TRUE(w->report().has_value());
  EXPECT_EQ(p.parameters["proposed_threshold_v"], w->report()->result["proposed_threshold_v"]);
  EXPECT_NEAR(p.parameters["proposed_threshold_v"].get<double>(), 1.4, 0.07);
  EXPECT_EQ(p.profile["lcd"]["pitch_h_um"], 294.0);
  auto events = run->events();
  ASSERT_TRUE(events.ok());
  bool result = false, phase = false;
  for (const auto& e : *events) {
    result = result || e.kind == "calibration_result";
    phase = phase || e.kind == "phase";
  }
  EXPECT_TRUE(result);
  EXPECT_TRUE(phase);
  w.reset();
  QDir(dir).removeRecursively();
}

TEST(CalibrationWizard, ResultsPageTakesOperatorAndEnvironmentIntoTheReport) {
  const QString dir = runDir("conditions");
  std::unique_ptr<CalibrationWizard> w = simulated("friction", dir, {}, quick());
  w->show();
  settle(*w);
  EXPECT_EQ(w->exportReport(dir + "/early.html").error().code, WorkbenchErrc::NoSession);
  w->next();
  settle(*w);
  w->next();
  settle(*w);
  ASSERT_EQ(w->currentId(), CalibrationWizard::ResultsPage);
  // Typed into the results page's fields, as an operator would.
  auto* op = w->currentPage()->findChild<QLineEdit*>("operatorName");
  auto* temp = w->currentPage()->findChild<QDoubleSpinBox*>("temperatureC");
  auto* notes = w->currentPage()->findChild<QLineEdit*>("notes");
  ASSERT_TRUE(op && temp && notes);
  EXPECT_TRUE(std::isnan(w->conditions().temperatureC)) << "not entered until typed";
  QTest::keyClicks(op, "C. Metrologist");
  temp->setValue(20.4);
  QTest::keyClicks(notes, "lab B");
  EXPECT_EQ(w->conditions().operatorName, "C. Metrologist");
  const QString html = dir + "/friction.html";
  const Status st = w->exportReport(html);
  ASSERT_TRUE(st.ok()) << st.error().message;
  QFile f(html);
  ASSERT_TRUE(f.open(QIODevice::ReadOnly));
  const QString page = QString::fromUtf8(f.readAll());
  EXPECT_TRUE(page.contains("<td>Operator</td><td>C. Metrologist</td>")) << "stored in the report";
  EXPECT_TRUE(page.contains("<td>Ambient temperature [°C]</td><td>20.4</td>"));
  EXPECT_TRUE(page.contains("Values with uncertainty"));
  EXPECT_EQ(w->exportReport(dir + "/friction.txt").error().code, WorkbenchErrc::ReportFormat);
  // Retry: the next session's run file stores them.
  w->back();
  settle(*w);
  w->next();
  settle(*w);
  ASSERT_EQ(w->currentId(), CalibrationWizard::ResultsPage);
  auto run = RunFileReader::open(w->lastRunFile().toStdString());
  ASSERT_TRUE(run.ok());
  EXPECT_EQ(run->provenance().parameters["conditions"]["operator"], "C. Metrologist");
  w.reset();
  QDir(dir).removeRecursively();
}

TEST(CalibrationWizard, UnwritableRunFolderRefusesToMeasure) {
  const QString dir = runDir("unwritable");
  std::filesystem::create_directories(dir.toStdString());
  const QString blocker = dir + "/file";
  { std::ofstream(blocker.toStdString()) << "x"; }
  std::unique_ptr<CalibrationWizard> w = simulated("magnification", blocker + "/runs", {}, quick());  // under a file
  w->show();
  settle(*w);
  w->next();
  settle(*w);
  EXPECT_EQ(w->stepState(CalibrationWizard::MeasurePage), CalibrationStepState::Failed);
  EXPECT_TRUE(pageText(*w).contains("every session is recorded")) << pageText(*w).toStdString();
  w->rig().tick();
  EXPECT_EQ(w->simulation()->plant().axisX().appliedVolts(), 0.0);
  w.reset();
  QDir(dir).removeRecursively();
}
