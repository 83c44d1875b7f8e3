// The friction, coaxial and identification wizards of the workbench on a StageLink stage
// (`mtp stage-emulator --pty`, a child process): each runs through the device from the preflight to
// its results and gives what the same wizard gives on the simulated bench, within the tolerance
// stated with each test. Short settings (one friction ramp per direction, four coaxial angles, the
// chirp at a fifth of its length) keep each test within seconds of device time.
#include <gtest/gtest.h>

#include <QApplication>
#include <QDir>
#include <QTest>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>

#include "../app/StageEmulatorProcess.h"
#include "WizardTestSupport.h"
#include "mtp/widgets/CalibrationWizard.h"
#include "mtp/widgets/MainWindow.h"
#include "mtp/widgets/StageConnection.h"

using namespace mtp;

namespace {

QString runDir(const std::string& name) {
  const auto d =
      std::filesystem::temp_directory_path() / ("mtp-stage-wizards-" + std::to_string(::getpid()) + "-" + name);
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return QString::fromStdString(d.string());
}

// Preflight → measurement → results; the report's result (null and a test failure when a step
// does not pass). `timeoutMs`: the measurement's bound at the device's pace.
nlohmann::json runToResults(CalibrationWizard& w, int timeoutMs) {
  using testing_support::nextEnabled;
  using testing_support::settle;
  w.show();
  settle(w);
  if (!nextEnabled(w)) {
    ADD_FAILURE() << w.kind() << ": the preflight does not pass";
    return nullptr;
  }
  w.next();
  if (!QTest::qWaitFor(
          [&] {
            QApplication::processEvents();
            return w.stepState(CalibrationWizard::MeasurePage) != CalibrationStepState::Running;
          },
          timeoutMs)) {
    ADD_FAILURE() << w.kind() << ": the measurement did not end within " << timeoutMs << " ms";
    w.cancelMeasurement();
    settle(w);
    return nullptr;
  }
  settle(w);
  if (w.stepState(CalibrationWizard::MeasurePage) != CalibrationStepState::Done) {
    ADD_FAILURE() << w.kind() << ": the measurement failed";
    return nullptr;
  }
  w.next();
  settle(w);
  if (!w.report().has_value()) {
    ADD_FAILURE() << w.kind() << ": no report";
    return nullptr;
  }
  return w.report()->result;
}

// The wizard `kind` on the device of `emulatorArgs` (through the workbench's connection) and on the
// simulated bench with `truth`, both with `settings`: their results.
struct BothResults {
  nlohmann::json stage, simulated;
};

BothResults onStageAndSimulated(const std::string& kind, const std::string& emulatorArgs, const SimulationTruth& truth,
                                const CalibrationSettings& settings, int timeoutMs) {
  BothResults r;
  const QString dir = runDir(kind);
  MainWindow w;  // both wizards on the workbench's setup
  {
    std::unique_ptr<CalibrationWizard> sim(CalibrationWizard::simulated(kind, w.setup(), truth, {}, settings));
    sim->setRunDirectory(dir);
    r.simulated = runToResults(*sim, timeoutMs);
  }
  cli_test::StageEmulatorProcess e("--pty --watchdog-periods 50 " + emulatorArgs);
  if (e.stage().empty()) {
    ADD_FAILURE() << "the emulator did not start";
    return r;
  }
  w.stageConnection()->connectTo(QString::fromStdString(e.stage()));
  if (!QTest::qWaitFor([&] { return w.stageConnection()->state() != StageConnection::State::Connecting; }, 8000) ||
      !w.stageConnection()->isConnected()) {
    ADD_FAILURE() << "cannot connect to " << e.stage();
    return r;
  }
  std::unique_ptr<CalibrationWizard> wiz(
      CalibrationWizard::onStage(kind, w.stageConnection()->driver(), w.setup(), {}, settings));
  if (wiz->stageRig() == nullptr) {
    ADD_FAILURE() << kind << ": not on the StageLink stage";
    return r;
  }
  wiz->setRunDirectory(dir);
  r.stage = runToResults(*wiz, timeoutMs);
  EXPECT_FALSE(w.stageConnection()->driver()->linkLost()) << w.stageConnection()->driver()->linkError();
  EXPECT_GT(w.stageConnection()->driver()->counters().frames, 500u) << "the wizard ran on the device's frames";
  std::cout << kind << " on the device: " << r.stage.dump() << "\n"
            << kind << " on the simulation: " << r.simulated.dump() << '\n';
  wiz.reset();
  QDir(dir).removeRecursively();
  return r;
}

}  // namespace

// Breakaway 0.3 V on the device and in the simulation: the threshold of each axis and direction
// within 10 % of the simulated bench's (the CLI's `calibrate friction --stage` bound).
TEST(WorkbenchStageWizards, FrictionThroughTheDeviceFindsWhatTheSimulationFinds) {
  SimulationTruth truth;
  truth.friction = true;
  truth.breakawayV = 0.3;
  CalibrationSettings s;
  s.repeats = 1;
  const BothResults r = onStageAndSimulated("friction", "--friction on --breakaway-v 0.3", truth, s, 60000);
  ASSERT_TRUE(r.stage.is_object());
  ASSERT_TRUE(r.simulated.is_object());
  for (const char* k : {"x+", "x-", "y+", "y-"}) {
    const double dev = r.stage.at("threshold_v").at(k).get<double>();
    const double sim = r.simulated.at("threshold_v").at(k).get<double>();
    EXPECT_NEAR(dev / sim, 1.0, 0.1) << k << ": device " << dev << " V, simulation " << sim << " V";
  }
}

// The same optics on both benches: the rotation axis offset within 0.1 px of the simulated bench's
// and the circle the target draws as θ turns through the device (its radius) within 0.05 px.
TEST(WorkbenchStageWizards, CoaxialThroughTheDeviceFindsWhatTheSimulationFinds) {
  SimulationTruth truth;
  truth.friction = false;
  CalibrationSettings s;
  s.angles = 4;
  const BothResults r = onStageAndSimulated("coaxial", "", truth, s, 60000);
  ASSERT_TRUE(r.stage.is_object());
  ASSERT_TRUE(r.simulated.is_object());
  for (std::size_t i = 0; i < 2; ++i)
    EXPECT_NEAR(r.stage.at("axis_offset_px")[i].get<double>(), r.simulated.at("axis_offset_px")[i].get<double>(), 0.1)
        << "axis offset " << i << ": device " << r.stage.at("axis_offset_px") << ", simulation "
        << r.simulated.at("axis_offset_px");
  EXPECT_NEAR(r.stage.at("radius_px").get<double>(), r.simulated.at("radius_px").get<double>(), 0.05);
  EXPECT_LT(r.stage.at("residual_rms_px").get<double>(), 0.05);
}

// The chirp at a fifth of its length (6 s, then 3 s held out) on the device's plant without
// friction: the ARX poles within 2 % and the gain within 20 % of the simulated bench's (the gain
// sees the link's one period of transport delay, docs/stagelink.md §5), a fit above 50 %.
TEST(WorkbenchStageWizards, SysidThroughTheDeviceIdentifiesWhatTheSimulationDoes) {
  SimulationTruth truth;
  truth.friction = false;
  CalibrationSettings s;
  s.chirpScale = 0.2;
  const BothResults r = onStageAndSimulated("sysid", "", truth, s, 60000);
  ASSERT_TRUE(r.stage.is_object());
  ASSERT_TRUE(r.simulated.is_object());
  for (const char* k : {"a1", "a2"}) {
    const double sim = r.simulated.at(k).get<double>();
    EXPECT_NEAR(r.stage.at(k).get<double>(), sim, 0.02 * std::abs(sim)) << k << ": " << r.stage.dump();
  }
  EXPECT_NEAR(r.stage.at("b0").get<double>() / r.simulated.at("b0").get<double>(), 1.0, 0.2) << r.stage.dump();
  EXPECT_GT(r.stage.at("fit_percent").get<double>(), 50.0) << r.stage.dump();
}
