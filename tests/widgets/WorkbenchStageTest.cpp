// The workbench on a StageLink stage: Hardware → Stage… connects off the GUI thread to
// `mtp stage-emulator --pty` (a child process), shows the handshake and the link counters, stores
// the choice in the profile (hardware.stage) and turns the stage's badge to HARDWARE; a run, a jog
// (hold run) and a calibration wizard then go through the device; the e-stop reaches the device's
// drive output (measured against the firmware's device code on a pty, StageLinkPeer, in periods).
#include <gtest/gtest.h>

#include <QApplication>
#include <QDir>
#include <QPushButton>
#include <QSignalSpy>
#include <QStatusBar>
#include <QTest>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "../app/StageEmulatorProcess.h"
#include "../core/hw/PrivateNetwork.h"
#include "../core/hw/StageLinkPeer.h"
#include "../core/runtime/StartSceneVideo.h"
#include "WizardTestSupport.h"
#include "mtp/io/ProfileFile.h"
#include "mtp/io/RunFileReader.h"
#include "mtp/widgets/CalibrationWizard.h"
#include "mtp/widgets/MainWindow.h"
#include "mtp/widgets/RunController.h"
#include "mtp/widgets/RunPanel.h"
#include "mtp/widgets/RunStatusWidget.h"
#include "mtp/widgets/StageConnection.h"
#include "mtp/widgets/StageDialog.h"

using namespace mtp;

namespace {

std::filesystem::path testDir(const std::string& name) {
  const auto d =
      std::filesystem::temp_directory_path() / ("mtp-workbench-stage-" + std::to_string(::getpid()) + "-" + name);
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

std::filesystem::path profileCopy(const std::filesystem::path& dir) {
  const auto p = dir / "profile.json";
  std::filesystem::copy_file(std::filesystem::path(MTP_SOURCE_DIR) / "resources/profiles/default.json", p,
                             std::filesystem::copy_options::overwrite_existing);
  return p;
}

// A 0.6 s, 150 µm line then hold (short enough for a real-time test).
std::filesystem::path shortPath(const std::filesystem::path& dir) {
  const auto p = dir / "short.csv";
  std::ofstream(p) << "t_s,x_um,y_um\n0,0,0\n0.6,150,0\n1.0,150,0\n";
  return p;
}

void screenshot(QWidget& w, const std::string& name) {
  const QByteArray dir = qgetenv("MTP_SCREENSHOT_DIR");
  if (dir.isEmpty()) return;
  QDir().mkpath(QString::fromUtf8(dir));
  QApplication::processEvents();
  w.grab().save(QString::fromUtf8(dir) + "/" + QString::fromStdString(name) + ".png");
}

bool connectStage(MainWindow& w, const std::string& spec, const StageLinkOptions& options = {}) {
  w.stageConnection()->connectTo(QString::fromStdString(spec), options);
  return QTest::qWaitFor([&] { return w.stageConnection()->state() != StageConnection::State::Connecting; }, 8000) &&
         w.stageConnection()->isConnected();
}

}  // namespace

TEST(WorkbenchStage, DialogConnectsOffTheGuiThreadShowsTheLinkAndStoresTheChoice) {
  cli_test::StageEmulatorProcess e("--pty --watchdog-periods 50");
  ASSERT_FALSE(e.stage().empty());
  const auto dir = testDir("dialog");
  const auto profile = profileCopy(dir);
  MainWindow w;
  QString error;
  ASSERT_TRUE(w.loadProfile(QString::fromStdString(profile.string()), &error)) << error.toStdString();
  w.show();
  EXPECT_FALSE(w.statusWidget()->stageHardware());
  StageDialog* d = w.openStageDialog();
  ASSERT_NE(d, nullptr);
  d->setSpecText(QString::fromStdString(e.stage()));
  d->findChild<QPushButton*>("stageConnect")->click();
  // The click returned before the device answered: the GUI thread never waits for it.
  EXPECT_EQ(w.stageConnection()->state(), StageConnection::State::Connecting);
  EXPECT_TRUE(d->statusText().contains("connecting")) << d->statusText().toStdString();
  ASSERT_TRUE(QTest::qWaitFor([&] { return w.stageConnection()->isConnected(); }, 8000))
      << d->statusText().toStdString();
  EXPECT_TRUE(d->handshakeText().contains("protocol version 1")) << d->handshakeText().toStdString();
  EXPECT_TRUE(d->handshakeText().contains("0x5A6E0001")) << d->handshakeText().toStdString();
  EXPECT_TRUE(d->handshakeText().contains("1000 µs")) << d->handshakeText().toStdString();
  EXPECT_TRUE(d->handshakeText().contains("-12240")) << d->handshakeText().toStdString();
  ASSERT_TRUE(QTest::qWaitFor([&] { return w.stageConnection()->driver()->counters().frames > 300; }, 5000));
  QTest::qWait(2 * 1000 / StageDialog::kRefreshHz);
  EXPECT_TRUE(d->countersText().contains("frames ")) << d->countersText().toStdString();
  EXPECT_FALSE(d->countersText().startsWith("frames 0,")) << d->countersText().toStdString();
  EXPECT_TRUE(d->countersText().contains("missed max")) << d->countersText().toStdString();
  // The badges: the camera is the synthetic one, the stage the device.
  EXPECT_TRUE(w.statusWidget()->stageHardware());
  EXPECT_FALSE(w.statusWidget()->cameraHardware());
  EXPECT_TRUE(w.statusWidget()->text().contains("STAGE HARDWARE")) << w.statusWidget()->text().toStdString();
  EXPECT_TRUE(w.statusWidget()->text().contains("CAMERA SIMULATION")) << w.statusWidget()->text().toStdString();
  // Stored in the profile's file: the next start connects to it again.
  EXPECT_EQ(loadProfile(profile).setup.hardware.stage, e.stage());
  d->resize(720, 360);
  screenshot(*d, "stage-dialog-connected");
  screenshot(*w.statusBar(), "status-bar-stage-hardware");

  d->findChild<QPushButton*>("stageDisconnect")->click();
  EXPECT_FALSE(w.stageConnection()->isConnected());
  EXPECT_FALSE(w.statusWidget()->stageHardware());
  EXPECT_TRUE(loadProfile(profile).setup.hardware.stage.empty());
  std::filesystem::remove_all(dir);
}

TEST(WorkbenchStage, AMissingDeviceSaysWhyAndTheSimulatedStageStays) {
  MainWindow w;
  StageDialog* d = w.openStageDialog();
  d->setSpecText("serial:/nonexistent/ttyACM7");
  d->connectToSpec();
  ASSERT_TRUE(
      QTest::qWaitFor([&] { return w.stageConnection()->state() == StageConnection::State::Disconnected; }, 5000));
  EXPECT_TRUE(d->statusText().contains("/nonexistent/ttyACM7")) << d->statusText().toStdString();
  EXPECT_TRUE(w.statusBar()->currentMessage().contains("simulated stage"))
      << w.statusBar()->currentMessage().toStdString();
  EXPECT_FALSE(w.statusWidget()->stageHardware());
  EXPECT_EQ(w.controller()->stage(), nullptr);
}

TEST(WorkbenchStage, AJogAndARunGoThroughTheEmulator) {
  cli_test::StageEmulatorProcess e("--pty --watchdog-periods 50");
  ASSERT_FALSE(e.stage().empty());
  const auto dir = testDir("run");
  MainWindow w;
  w.controller()->setRunDirectory(QString::fromStdString((dir / "runs").string()));
  w.show();
  ASSERT_TRUE(connectStage(w, e.stage()));
  // Jog from idle: a hold run on the device, the jog moves the stage the device measures.
  Pose2 encoder;
  std::size_t holdTicks = 0;
  QObject::connect(w.controller(), &RunController::ticksDrained, [&](const std::vector<TickSample>& t) {
    holdTicks += t.size();
    if (!t.empty()) encoder = Pose2{t.back().encoder[0], t.back().encoder[1], t.back().encoder[2]};
  });
  ASSERT_TRUE(w.startHoldRun().ok());
  ASSERT_TRUE(w.controller()->holdRun());
  ASSERT_TRUE(QTest::qWaitFor([&] { return w.controller()->jogReady(); }, 3000));
  // Wait until the hold has the stage still.
  double start = 1e9;
  ASSERT_TRUE(QTest::qWaitFor(
      [&] {
        const double before = encoder.x;
        QTest::qWait(200);
        const bool still = holdTicks > 100 && std::abs(encoder.x - before) < 1.0;
        start = encoder.x;
        return still;
      },
      8000));
  ASSERT_TRUE(w.controller()->jog(Axis::X, 40.0).ok());
  EXPECT_TRUE(QTest::qWaitFor([&] { return std::abs(encoder.x - start - 40.0) < 4.0; }, 5000))
      << "encoder moved " << encoder.x - start << " µm of 40";
  ASSERT_TRUE(w.controller()->jog(Axis::X, -40.0).ok());  // back: the run starts where the stage is
  EXPECT_TRUE(QTest::qWaitFor([&] { return std::abs(encoder.x - start) < 4.0; }, 5000));
  w.controller()->endHold();

  ASSERT_TRUE(w.runPanel()->selectPath(QString::fromStdString(shortPath(dir).string())));
  std::optional<RunSummary> ended;
  QObject::connect(w.controller(), &RunController::runEnded, [&](const RunSummary& s) { ended = s; });
  QString error;
  ASSERT_TRUE(w.startRun(&error)) << error.toStdString();
  EXPECT_EQ(w.controller()->runConfig().pacing, Pacing::Device);
  EXPECT_EQ(w.controller()->runConfig().vision, VisionMode::Render);
  ASSERT_TRUE(QTest::qWaitFor([&] { return ended.has_value(); }, 20000));
  EXPECT_TRUE(ended->completed) << (ended->faults.empty() ? "" : toString(ended->faults[0]));
  EXPECT_TRUE(ended->faults.empty());
  EXPECT_LT(ended->maxDevUm, 10.0);
  EXPECT_GT(ended->ticks, 900u);
  {
    auto reader = RunFileReader::open(w.controller()->lastRunFile().toStdString());
    ASSERT_TRUE(reader.ok()) << reader.error().message;
    auto events = reader->events();
    ASSERT_TRUE(events.ok());
    bool stageEvent = false;
    for (const auto& ev : *events) stageEvent |= ev.kind == "stage";
    EXPECT_TRUE(stageEvent) << "the run file names the device";
  }

  EXPECT_FALSE(w.controller()->stage()->linkLost());
  std::filesystem::remove_all(dir);
}

TEST(WorkbenchStage, CalibrationWizardsRunOnTheStageAndHoldItWhileOpen) {
  cli_test::StageEmulatorProcess e("--pty --watchdog-periods 50");
  ASSERT_FALSE(e.stage().empty());
  const auto dir = testDir("wizard");
  MainWindow w;
  ASSERT_TRUE(connectStage(w, e.stage()));
  for (const std::string kind : {"camera_target", "magnification"}) {
    CalibrationWizard* wiz = w.openCalibration(kind);
    ASSERT_NE(wiz, nullptr) << kind;
    ASSERT_NE(wiz->stageRig(), nullptr) << kind << ": on the StageLink stage";
    EXPECT_EQ(wiz->simulation(), nullptr);
    wiz->setRunDirectory(QString::fromStdString(dir.string()));
    QString error;
    EXPECT_FALSE(w.startRun(&error)) << kind << ": a run would drive the stage the wizard holds";
    EXPECT_TRUE(error.contains("calibration")) << error.toStdString();
    testing_support::settle(*wiz);
    ASSERT_TRUE(testing_support::nextEnabled(*wiz)) << kind << ": preflight must pass";
    wiz->next();
    ASSERT_TRUE(QTest::qWaitFor(
        [&] {
          testing_support::settle(*wiz);
          return wiz->stepState(CalibrationWizard::MeasurePage) != CalibrationStepState::Running;
        },
        30000));
    ASSERT_EQ(wiz->stepState(CalibrationWizard::MeasurePage), CalibrationStepState::Done) << kind;
    wiz->next();
    testing_support::settle(*wiz);
    ASSERT_TRUE(wiz->report().has_value()) << kind;
    if (kind == "magnification") {
      EXPECT_NEAR(wiz->report()->result.at("inv_magnification").get<double>() / w.setup().camera.invMagnification, 1.0,
                  1e-3);
    }
    wiz->close();
    QApplication::processEvents();
  }
  EXPECT_FALSE(w.stageConnection()->driver()->linkLost());
  std::filesystem::remove_all(dir);
}

// A hardware camera (a recording of the start scene) together with the device: the camera opens off
// the GUI thread, the run goes through the device on its frames and the camera's, both badges say
// HARDWARE, and the stage is held at the start.
TEST(WorkbenchStage, AHardwareCameraAndTheDeviceRunTogether) {
  cli_test::StageEmulatorProcess e("--pty --watchdog-periods 50");
  ASSERT_FALSE(e.stage().empty());
  const auto dir = testDir("camera");
  MainWindow w;
  w.controller()->setRunDirectory(QString::fromStdString((dir / "runs").string()));
  w.show();
  ASSERT_TRUE(connectStage(w, e.stage()));
  const auto video = testing_support::writeStartSceneVideo(w.setup(), 60, "stage-gui");
  ASSERT_FALSE(video.empty()) << "no MJPEG writer";
  w.setCameraSource(QString::fromStdString(video.string()));
  const auto hold = dir / "hold.csv";
  std::ofstream(hold) << "t_s,x_um,y_um\n0,0,0\n0.4,0,0\n";
  ASSERT_TRUE(w.runPanel()->selectPath(QString::fromStdString(hold.string())));
  std::optional<RunSummary> ended;
  QObject::connect(w.controller(), &RunController::runEnded, [&](const RunSummary& s) { ended = s; });
  QString error;
  ASSERT_TRUE(w.startRun(&error)) << error.toStdString();
  ASSERT_TRUE(QTest::qWaitFor([&] { return !w.controller()->connecting(); }, 5000));
  ASSERT_NE(w.controller()->session(), nullptr) << "the run started once the camera answered";
  EXPECT_TRUE(w.controller()->session()->hardwareCamera());
  EXPECT_NE(w.controller()->session()->cameraDescription().find("VideoCapture"), std::string::npos)
      << w.controller()->session()->cameraDescription();
  EXPECT_EQ(w.controller()->runConfig().pacing, Pacing::Device);
  EXPECT_TRUE(w.statusWidget()->stageHardware());
  EXPECT_TRUE(w.statusWidget()->cameraHardware());
  ASSERT_TRUE(QTest::qWaitFor([&] { return ended.has_value(); }, 10000));
  EXPECT_TRUE(ended->completed) << (ended->faults.empty() ? "" : toString(ended->faults[0]));
  EXPECT_GE(ended->frames, 10u);
  EXPECT_LT(ended->maxDevUm, 10.0);
  EXPECT_FALSE(w.stageConnection()->driver()->linkLost());
  std::filesystem::remove(video);
  std::filesystem::remove_all(dir);
}

namespace {

// GUI e-stop click → the device's drive output is zero, from the device's own record: the firmware
// stamps (HAL time_us) the receipt of the ESTOP frame that zeroed its output, and the click's host
// time is put on that device clock (StageLinkPeer::deviceUs). Contract: within 2 periods, every
// trial. MTP_ESTOP_TRIALS sets the number of trials (default 12); the sorted figures are printed.
std::vector<std::int64_t> eStopTrials(test::StageLinkPeer& peer) {
  std::vector<std::int64_t> us;
  MainWindow w;
  // Link loss is not what is measured: a loaded machine running other real-time tests beside this
  // one can leave the pty silent for 50 ms (the default), so the link is given 500 periods.
  StageLinkOptions tolerant;
  tolerant.linkLossPeriods = 500;
  if (!connectStage(w, peer.spec(), tolerant)) {
    ADD_FAILURE() << "cannot connect to " << peer.spec();
    return us;
  }
  auto* eStop = w.runPanel()->findChild<QPushButton*>("eStopButton");
  if (eStop == nullptr) {
    ADD_FAILURE() << "no e-stop button";
    return us;
  }
  const QByteArray env = qgetenv("MTP_ESTOP_TRIALS");
  const int trials = env.isEmpty() ? 12 : std::max(1, env.toInt());
  for (int i = 0; i < trials; ++i) {
    if (!w.startHoldRun().ok()) {
      ADD_FAILURE() << "trial " << i << ": the hold run does not start";
      break;
    }
    if (!QTest::qWaitFor(
            [&] {
              const auto log = peer.log();
              return log.size() > 50 && log.back().enabled && log[log.size() - 20].enabled;
            },
            5000)) {
      ADD_FAILURE() << "trial " << i << ": the hold run does not drive the device";
      break;
    }
    const std::uint32_t before = peer.device().estops;
    const std::int64_t clickNs = test::peerNowNs();
    eStop->click();
    if (!QTest::qWaitFor([&] { return peer.device().estops > before; }, 2000)) {
      ADD_FAILURE() << "trial " << i << ": no ESTOP frame reached the device";
      break;
    }
    const stagelink_device d = peer.device();
    EXPECT_EQ(d.output_enabled, 0);
    EXPECT_TRUE(d.faults & STAGELINK_ST_FAULT_ESTOP);
    us.push_back(static_cast<std::int64_t>(d.estop_time_us) - peer.deviceUs(clickNs));
    w.controller()->resetEStop();
    if (!QTest::qWaitFor([&] { return !w.controller()->active(); }, 3000)) {
      ADD_FAILURE() << "trial " << i << ": the run does not end after the e-stop";
      break;
    }
  }
  EXPECT_FALSE(w.stageConnection()->driver()->linkLost());
  std::sort(us.begin(), us.end());
  std::cout << "e-stop click → device output zero on " << peer.spec() << " (µs of device time, sorted, "
            << (peer.realtime() ? "device SCHED_FIFO" : "device at normal priority") << "):";
  for (std::int64_t u : us) std::cout << ' ' << u;
  std::cout << '\n';
  return us;
}

void expectWithinTwoPeriods(const std::vector<std::int64_t>& us, const test::StageLinkPeer& peer) {
  ASSERT_FALSE(us.empty());
  const std::int64_t contract = 2 * static_cast<std::int64_t>(peer.periodUs());
  for (std::size_t i = 0; i < us.size(); ++i) {
    EXPECT_GE(us[i], 0) << "zeroed before the click: the clocks are not one";
    EXPECT_LE(us[i], contract) << "trial (sorted) " << i << ": " << us[i] << " µs > 2 periods";
  }
  ::testing::Test::RecordProperty("estop_us_max", std::to_string(us.back()));
}

}  // namespace

// Run serially (ctest: widgets_estop_pty, RUN_SERIAL, sets MTP_SERIAL_TESTS=1): the pty's bytes
// are moved by a kernel worker at normal priority, which other test processes' real-time loops on
// a 2-core machine delay by several ms (measured up to 16 ms beside the other WorkbenchStage tests;
// UDP stays under 0.2 ms there). A board on USB or a UART does not go through that worker.
TEST(WorkbenchStage, TheEStopReachesTheDeviceOutputWithinTwoPeriodsOverAPty) {
  if (std::getenv("MTP_SERIAL_TESTS") == nullptr) GTEST_SKIP() << "runs serially: ctest -R widgets_estop_pty";
  auto peer = test::StageLinkPeer::pty(1000, 1, 20);
  ASSERT_TRUE(peer);
  expectWithinTwoPeriods(eStopTrials(*peer), *peer);
}

TEST(WorkbenchStage, TheEStopReachesTheDeviceOutputWithinTwoPeriodsOverUdp) {
  std::string why;
  if (!test::enterPrivateNetwork(why)) GTEST_SKIP() << why;
  auto peer = test::StageLinkPeer::udp(1000, 20);
  ASSERT_TRUE(peer);
  expectWithinTwoPeriods(eStopTrials(*peer), *peer);
}
