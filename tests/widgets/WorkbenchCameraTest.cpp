// The camera dock shows the run's own frames (RunSession::latestFrame), the target window is fed
// through the runtime's TargetSink, a hardware camera (a video file here) turns the badge to
// HARDWARE, and a missing camera gives a clear message while the rest runs on the simulation.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <QComboBox>
#include <QFile>
#include <QLabel>
#include <QMessageBox>
#include <QSignalSpy>
#include <QStatusBar>
#include <QTest>
#include <QTimer>
#include <filesystem>
#include <memory>

#include "../core/runtime/StartSceneVideo.h"
#include "mtp/runtime/LiveFrame.h"
#include "mtp/target/TargetRasterizer.h"
#include "mtp/widgets/CameraDialog.h"
#include "mtp/widgets/CameraPanel.h"
#include "mtp/widgets/ImageView.h"
#include "mtp/widgets/MainWindow.h"
#include "mtp/widgets/RunController.h"
#include "mtp/widgets/RunPanel.h"
#include "mtp/widgets/RunStatusWidget.h"
#include "mtp/widgets/TargetWindow.h"
#include "mtp/widgets/TargetWindowSink.h"

namespace {

/// A local TCP port: listening but never accepting (`answer` false: the kernel completes the
/// handshake, then nothing is ever sent — a stream server that hangs), or closed again at once.
struct LocalPort {
  int fd = -1;
  int port = 0;
  explicit LocalPort(bool listening) {
    fd = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    socklen_t len = sizeof a;
    if (fd < 0 || ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 ||
        ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len) != 0 || (listening && ::listen(fd, 8) != 0))
      return;
    port = ntohs(a.sin_port);
    if (!listening) close();
  }
  void close() {
    if (fd >= 0) ::close(fd);
    fd = -1;
  }
  ~LocalPort() { close(); }
  QString url() const { return QStringLiteral("http://127.0.0.1:%1/stream").arg(port); }
};

void selectVision(mtp::MainWindow& w, mtp::VisionMode mode) {
  auto* vision = w.runPanel()->findChild<QComboBox*>("visionCombo");
  ASSERT_NE(vision, nullptr);
  vision->setCurrentIndex(vision->findData(int(mode)));
}

}  // namespace

TEST(WorkbenchCamera, DockShowsTheSessionsFrameAndTheSinkFeedsTheTargetWindow) {
  mtp::MainWindow w;
  w.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&w));
  selectVision(w, mtp::VisionMode::Render);
  ASSERT_TRUE(w.runPanel()->selectPath("line"));
  std::vector<std::shared_ptr<const mtp::LiveFrame>> live;
  QObject::connect(w.controller(), &mtp::RunController::liveFrame,
                   [&](const std::shared_ptr<const mtp::LiveFrame>& f) { live.push_back(f); });
  std::optional<mtp::TargetState> lastTarget;
  QObject::connect(w.targetSink(), &mtp::TargetWindowSink::targetImageReady,
                   [&](const mtp::TargetState& s, const QImage&) { lastTarget = s; });
  const QImage idleTarget = w.targetWindow()->targetImage();
  QString error;
  ASSERT_TRUE(w.startRun(&error)) << error.toStdString();
  ASSERT_TRUE(QTest::qWaitFor([&] { return live.size() >= 3 && lastTarget && lastTarget->sequence >= 3; }, 30000));
  w.controller()->stop();

  // Camera dock: the image shown is, pixel for pixel, the frame the vision thread estimated, and the
  // overlay is that frame's estimate.
  const mtp::CameraPanel* cam = w.cameraPanel();
  const auto& shown = *live.back();
  EXPECT_EQ(cam->lastSequence(), shown.sequence);
  ASSERT_TRUE(shown.estimated) << shown.error;
  const QImage img = cam->view()->image();
  ASSERT_EQ(img.width(), shown.gray.cols);
  ASSERT_EQ(img.height(), shown.gray.rows);
  int differing = 0;
  for (int v = 0; v < img.height(); ++v) {
    const uchar* a = img.constScanLine(v);
    const uchar* b = shown.gray.ptr<uchar>(v);
    for (int u = 0; u < img.width(); ++u) differing += a[u] != b[u];
  }
  EXPECT_EQ(differing, 0);
  const mtp::CameraOverlay& o = cam->view()->overlay();
  ASSERT_TRUE(o.valid);
  EXPECT_DOUBLE_EQ(o.intersection.x(), shown.estimate.xPx);
  EXPECT_DOUBLE_EQ(o.xUm, shown.estimate.xUm);
  EXPECT_FALSE(o.transitionPoints.empty());
  EXPECT_EQ(w.monitorFrames(), static_cast<long long>(live.size()));
  // Frames come from the session at ≤ kLiveFrameHz, far fewer than its 60 frames/s.
  EXPECT_LT(shown.sequence, shown.jobIndex);

  // Target window: fed by the sink (control thread → GUI thread), showing the host's newest target.
  EXPECT_GT(w.targetSink()->received(), 0);
  EXPECT_GT(w.targetSink()->delivered(), 0);
  EXPECT_LE(w.targetSink()->delivered(), w.targetSink()->received());
  mtp::TargetLayout layout = w.setup().target;
  auto lcd = mtp::rasterizeTarget(w.setup().lcd, layout, lastTarget->placement);
  ASSERT_TRUE(lcd.ok());
  const QImage expected =
      QImage(lcd->rgb.data, lcd->rgb.cols, lcd->rgb.rows, int(lcd->rgb.step), QImage::Format_RGB888).copy();
  EXPECT_EQ(w.targetWindow()->targetImage(), expected);
  EXPECT_NE(w.targetWindow()->targetImage(), idleTarget);
}

TEST(WorkbenchCamera, DialogWithABadSourceSaysWhyAndAGoodFileShowsAFrame) {
  mtp::MainWindow w;
  w.show();
  mtp::CameraDialog* d = w.openCameraDialog();
  ASSERT_NE(d, nullptr);
  d->setSource("/no/such/camera.avi");
  QSignalSpy done(d, &mtp::CameraDialog::testFinished);
  d->test();
  ASSERT_TRUE(QTest::qWaitFor([&] { return done.count() > 0; }, 5000));
  EXPECT_FALSE(done.at(0).at(0).toBool());
  EXPECT_TRUE(d->resultText().contains("not available")) << d->resultText().toStdString();
  EXPECT_TRUE(d->resultText().contains("/no/such/camera.avi"));
  EXPECT_TRUE(w.statusBar()->currentMessage().contains("not available"));
  EXPECT_TRUE(d->testFrame().isNull());
  EXPECT_TRUE(w.statusWidget()->simulation());

  const auto video = mtp::testing_support::writeStartSceneVideo(w.setup(), 3, "dialog");
  ASSERT_FALSE(video.empty());
  d->setSource(QString::fromStdString(video.string()));
  d->test();
  ASSERT_TRUE(QTest::qWaitFor([&] { return done.count() > 1; }, 5000));
  EXPECT_TRUE(done.at(1).at(0).toBool()) << d->resultText().toStdString();
  EXPECT_EQ(d->testFrame().size(), QSize(640, 480));
  EXPECT_EQ(d->testFrame().pixelColor(320, 240).value() > 0 || d->testFrame().pixelColor(319, 240).value() > 0, true);
  d->close();
  std::filesystem::remove(video);
}

TEST(WorkbenchCamera, AFileCameraShowsHardwareAndAMissingOneFallsBackToSimulation) {
  mtp::MainWindow w;
  w.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&w));
  EXPECT_TRUE(w.statusWidget()->simulation());
  const auto video = mtp::testing_support::writeStartSceneVideo(w.setup(), 30, "badge");
  ASSERT_FALSE(video.empty());
  w.setCameraSource(QString::fromStdString(video.string()));
  EXPECT_FALSE(w.statusWidget()->simulation());
  EXPECT_TRUE(w.statusWidget()->text().startsWith("CAMERA HARDWARE"));
  ASSERT_TRUE(w.runPanel()->selectPath("line"));
  std::shared_ptr<const mtp::LiveFrame> frame;
  QObject::connect(w.controller(), &mtp::RunController::liveFrame,
                   [&](const std::shared_ptr<const mtp::LiveFrame>& f) { frame = f; });
  QString error;
  ASSERT_TRUE(w.startRun(&error)) << error.toStdString();
  // The file opens on the controller's worker thread; the run starts when it answers.
  ASSERT_TRUE(QTest::qWaitFor([&] { return !w.controller()->connecting(); }, 5000));
  ASSERT_NE(w.controller()->session(), nullptr);
  EXPECT_TRUE(w.controller()->session()->hardwareCamera());
  ASSERT_TRUE(QTest::qWaitFor([&] { return frame != nullptr; }, 5000));
  EXPECT_NE(frame->source.find("VideoCapture"), std::string::npos);
  EXPECT_TRUE(frame->estimated) << frame->error;
  EXPECT_TRUE(w.statusWidget()->text().startsWith("CAMERA HARDWARE"));
  w.controller()->stop();
  ASSERT_TRUE(QTest::qWaitFor([&] { return !w.controller()->active(); }, 5000));
  std::filesystem::remove(video);

  // A camera that is not there: clear message (status bar + box), the run goes on simulated.
  w.setCameraSource("/no/such/device.avi");
  ASSERT_TRUE(w.startRun(&error)) << error.toStdString();
  ASSERT_TRUE(QTest::qWaitFor([&] { return !w.controller()->connecting(); }, 5000));
  EXPECT_TRUE(w.statusBar()->currentMessage().contains("not available"))
      << w.statusBar()->currentMessage().toStdString();
  auto* box = w.findChild<QMessageBox*>("cameraMissingBox");
  ASSERT_NE(box, nullptr);
  EXPECT_TRUE(box->text().contains("/no/such/device.avi"));
  EXPECT_FALSE(w.controller()->session()->hardwareCamera());
  EXPECT_TRUE(w.statusWidget()->simulation());
  EXPECT_TRUE(w.controller()->session()->running());
  w.controller()->stop();
  box->close();
}

TEST(WorkbenchCamera, ProfileHardwareSectionIsReadAndABadValueIsRefused) {
  mtp::MainWindow w;
  const QString dir = QString::fromStdString(std::filesystem::temp_directory_path().string());
  const QString good = dir + QStringLiteral("/mtp-hw-profile-%1-good.json").arg(QCoreApplication::applicationPid());
  const QString bad = dir + QStringLiteral("/mtp-hw-profile-%1-bad.json").arg(QCoreApplication::applicationPid());
  nlohmann::json doc = mtp::toJson(w.setup());
  doc["hardware"] = {{"camera", 3}};
  {
    QFile f(good);
    ASSERT_TRUE(f.open(QIODevice::WriteOnly));
    f.write(QByteArray::fromStdString(doc.dump()));
  }
  doc["hardware"] = {{"camera", ""}};
  {
    QFile f(bad);
    ASSERT_TRUE(f.open(QIODevice::WriteOnly));
    f.write(QByteArray::fromStdString(doc.dump()));
  }
  QString error;
  ASSERT_TRUE(w.loadProfile(good, &error)) << error.toStdString();
  EXPECT_EQ(w.cameraSource(), "3");
  EXPECT_FALSE(w.statusWidget()->simulation());
  EXPECT_FALSE(w.loadProfile(bad, &error));
  EXPECT_TRUE(error.contains("hardware.camera")) << error.toStdString();
  EXPECT_EQ(w.cameraSource(), "3");  // the previous profile stays active
  QFile::remove(good);
  QFile::remove(bad);
}

TEST(WorkbenchCamera, AnUnreachableStreamNeverBlocksTheGuiThreadAndFallsBackWithAMessage) {
  mtp::MainWindow w;
  w.show();
  w.controller()->setCameraOpenTimeoutS(0.5);
  ASSERT_TRUE(w.runPanel()->selectPath("line"));
  auto* state = w.runPanel()->findChild<QLabel*>("etaLabel");
  ASSERT_NE(state, nullptr);
  // A server that takes the connection and never answers: without a timeout OpenCV's FFmpeg
  // back-end waits ≈ 30 s in open(), which used to happen on the GUI thread.
  LocalPort silent(true);
  ASSERT_GT(silent.port, 0);
  w.setCameraSource(silent.url());
  QString error;

  // Stop while connecting cancels the start: no run, no fallback.
  ASSERT_TRUE(w.startRun(&error)) << error.toStdString();
  EXPECT_TRUE(w.controller()->connecting());
  w.controller()->stop();
  EXPECT_FALSE(w.controller()->connecting());
  EXPECT_EQ(w.controller()->session(), nullptr);
  EXPECT_TRUE(w.statusBar()->currentMessage().contains("cancelled")) << w.statusBar()->currentMessage().toStdString();
  EXPECT_EQ(w.findChild<QMessageBox*>("cameraMissingBox"), nullptr);

  int beats = 0;
  QTimer beat;
  beat.setInterval(10);
  QObject::connect(&beat, &QTimer::timeout, [&] { ++beats; });
  beat.start();
  bool queuedRan = false;
  bool connectingWhenQueuedRan = false;
  ASSERT_TRUE(w.startRun(&error)) << error.toStdString();
  // startRun returned while the camera is still being opened: the GUI thread is free.
  EXPECT_TRUE(w.controller()->connecting());
  EXPECT_EQ(w.controller()->session(), nullptr);
  EXPECT_TRUE(state->text().contains("connecting")) << state->text().toStdString();
  EXPECT_TRUE(w.statusWidget()->text().startsWith("CAMERA HARDWARE"));
  QTimer::singleShot(0, [&] {
    queuedRan = true;
    connectingWhenQueuedRan = w.controller()->connecting();
  });
  int beatsWhileConnecting = 0;
  ASSERT_TRUE(QTest::qWaitFor(
      [&] {
        if (w.controller()->connecting()) beatsWhileConnecting = beats;
        return !w.controller()->connecting();
      },
      8000));
  EXPECT_TRUE(queuedRan);
  EXPECT_TRUE(connectingWhenQueuedRan) << "events are processed while the camera opens";
  EXPECT_GE(beatsWhileConnecting, 3) << "the GUI's timers kept running during the ≥ 0.5 s wait";
  // The message says which camera and why; the run goes on simulated, as for a missing file.
  const QString m = w.statusBar()->currentMessage();
  EXPECT_TRUE(m.contains("not available")) << m.toStdString();
  EXPECT_TRUE(m.contains(silent.url())) << m.toStdString();
  EXPECT_TRUE(m.contains("did not answer within 0.5 s")) << m.toStdString();
  auto* box = w.findChild<QMessageBox*>("cameraMissingBox");
  ASSERT_NE(box, nullptr);
  EXPECT_TRUE(box->text().contains(silent.url()));
  ASSERT_NE(w.controller()->session(), nullptr);
  EXPECT_FALSE(w.controller()->session()->hardwareCamera());
  EXPECT_TRUE(w.controller()->session()->running());
  EXPECT_TRUE(w.statusWidget()->simulation());
  w.controller()->stop();
  ASSERT_TRUE(QTest::qWaitFor([&] { return !w.controller()->active(); }, 5000));
  box->close();

  // A closed port: refused at once, the same fallback.
  LocalPort closed(false);
  ASSERT_GT(closed.port, 0);
  w.setCameraSource(closed.url());
  ASSERT_TRUE(w.startRun(&error)) << error.toStdString();
  ASSERT_TRUE(QTest::qWaitFor([&] { return !w.controller()->connecting(); }, 8000));
  EXPECT_TRUE(w.statusBar()->currentMessage().contains(closed.url())) << w.statusBar()->currentMessage().toStdString();
  ASSERT_NE(w.controller()->session(), nullptr);
  EXPECT_FALSE(w.controller()->session()->hardwareCamera());
  w.controller()->stop();
}
