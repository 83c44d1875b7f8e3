// The Camera dialog's GenICam part on Aravis' in-process Fake camera (GigE and USB3 Vision are not
// asked: nothing is sent on any network): the list on request in the background, the features
// with the camera's limits, Apply setting them and writing them into the source, the profile
// storing them under hardware.camera_options, and a run opening the camera with them.
#include "mtp/widgets/CameraDialog.h"

#include <gtest/gtest.h>

#include <QComboBox>
#include <QCoreApplication>
#include <QDoubleSpinBox>
#include <QFile>
#include <QLabel>
#include <QListWidget>
#include <QProgressBar>
#include <QPushButton>
#include <QSignalSpy>
#include <QSpinBox>
#include <QTest>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>

#include "mtp/hw/GenicamControl.h"
#include "mtp/runtime/LiveFrame.h"
#include "mtp/widgets/GenicamFeaturesPanel.h"
#include "mtp/widgets/MainWindow.h"
#include "mtp/widgets/RunController.h"
#include "mtp/widgets/RunPanel.h"

namespace {

constexpr mtp::GenicamSearch kFakeOnly{.gigeVision = false, .usb3Vision = false, .fake = true};

template <typename T>
T* child(QObject& parent, const char* name) {
  T* w = parent.findChild<T*>(name);
  EXPECT_NE(w, nullptr) << name;
  return w;
}

#ifdef MTP_HAVE_ARAVIS

bool waitIdle(mtp::CameraDialog& d) {
  return QTest::qWaitFor([&] { return !d.genicamBusy(); }, 10000);
}

TEST(CameraDialog, ListsTheFakeCameraInTheBackgroundAndShowsItsFeaturesWithTheirLimits) {
  mtp::CameraDialog d("");
  d.show();
  d.setSearch(kFakeOnly);
  QSignalSpy listed(&d, &mtp::CameraDialog::genicamListed);
  auto* list = child<QPushButton>(d, "genicamList");
  ASSERT_TRUE(list && list->isEnabled());
  QTest::mouseClick(list, Qt::LeftButton);
  // The click returned at once: the list runs on a worker thread, the busy bar shows meanwhile.
  EXPECT_TRUE(d.genicamBusy());
  EXPECT_TRUE(child<QProgressBar>(d, "genicamBusy")->isVisible());
  EXPECT_FALSE(list->isEnabled());
  ASSERT_TRUE(QTest::qWaitFor([&] { return listed.count() > 0; }, 10000));
  EXPECT_EQ(listed.at(0).at(0).toInt(), 1) << d.genicamStatus().toStdString();
  EXPECT_FALSE(child<QProgressBar>(d, "genicamBusy")->isVisible());
  auto* cameras = child<QListWidget>(d, "genicamCameras");
  ASSERT_EQ(cameras->count(), 1);
  EXPECT_TRUE(cameras->item(0)->text().contains("Aravis Fake")) << cameras->item(0)->text().toStdString();

  // Picking it fills the source and reads its features.
  QSignalSpy features(&d, &mtp::CameraDialog::genicamFeaturesDone);
  const QRect r = cameras->visualItemRect(cameras->item(0));
  QTest::mouseClick(cameras->viewport(), Qt::LeftButton, {}, r.center());
  EXPECT_EQ(d.source(), "aravis:Fake_1?fake=1");
  ASSERT_TRUE(QTest::qWaitFor([&] { return features.count() > 0; }, 10000));
  ASSERT_TRUE(features.at(0).at(0).toBool()) << features.at(0).at(1).toString().toStdString();
  ASSERT_TRUE(d.featuresPanel()->hasFeatures());
  auto* exposure = child<QDoubleSpinBox>(d, "genicamExposure");
  EXPECT_TRUE(exposure->isEnabled());
  EXPECT_DOUBLE_EQ(exposure->minimum(), 10.0);
  EXPECT_DOUBLE_EQ(exposure->maximum(), 1e7);
  EXPECT_EQ(exposure->suffix(), " µs");
  EXPECT_TRUE(child<QLabel>(d, "genicamExposureLimits")->text().startsWith("10 … 10000000 µs  (ExposureTimeAbs)"))
      << child<QLabel>(d, "genicamExposureLimits")->text().toStdString();
  auto* gain = child<QDoubleSpinBox>(d, "genicamGain");
  EXPECT_DOUBLE_EQ(gain->maximum(), 10.0);
  EXPECT_EQ(gain->suffix(), " (raw)");  // the fake camera's GainRaw has no unit
  EXPECT_EQ(child<QLabel>(d, "genicamGainLimits")->text(), "0 … 10, step 1  (GainRaw)");
  auto* width = child<QSpinBox>(d, "genicamRoiWidth");
  EXPECT_EQ(width->minimum(), 1);
  EXPECT_GE(width->maximum(), 320);
  auto* format = child<QComboBox>(d, "genicamPixelFormat");
  EXPECT_GE(format->findData("Mono8"), 0);
  EXPECT_GE(format->findData("Mono16"), 0);
  auto* trigger = child<QComboBox>(d, "genicamTrigger");
  EXPECT_EQ(trigger->currentText(), "free");
  EXPECT_GE(trigger->findText("software"), 0);
  // Values beyond the camera's limits cannot be entered: the editor holds its limit.
  exposure->setValue(1.0);
  EXPECT_DOUBLE_EQ(exposure->value(), 10.0);
}

TEST(CameraDialog, ApplySetsTheFeaturesReadsThemBackAndTheRunAndTheProfileUseThem) {
  mtp::MainWindow w;
  w.show();
  mtp::CameraDialog* d = w.openCameraDialog();
  ASSERT_NE(d, nullptr);
  d->setSource("aravis:Fake_1?fake=1");
  QSignalSpy features(d, &mtp::CameraDialog::genicamFeaturesDone);
  QTest::mouseClick(child<QPushButton>(*d, "genicamRead"), Qt::LeftButton);
  ASSERT_TRUE(QTest::qWaitFor([&] { return features.count() > 0; }, 10000));
  ASSERT_TRUE(features.at(0).at(0).toBool()) << features.at(0).at(1).toString().toStdString();
  child<QDoubleSpinBox>(*d, "genicamExposure")->setValue(2500);
  child<QDoubleSpinBox>(*d, "genicamGain")->setValue(3);
  child<QDoubleSpinBox>(*d, "genicamFrameRate")->setValue(25);
  child<QSpinBox>(*d, "genicamRoiX")->setValue(16);
  child<QSpinBox>(*d, "genicamRoiY")->setValue(8);
  child<QSpinBox>(*d, "genicamRoiWidth")->setValue(320);
  child<QSpinBox>(*d, "genicamRoiHeight")->setValue(240);
  auto* format = child<QComboBox>(*d, "genicamPixelFormat");
  format->setCurrentIndex(format->findData("Mono8"));
  auto* apply = child<QPushButton>(*d, "genicamApply");
  ASSERT_TRUE(apply->isEnabled());
  QTest::mouseClick(apply, Qt::LeftButton);
  EXPECT_TRUE(d->genicamBusy());
  ASSERT_TRUE(QTest::qWaitFor([&] { return features.count() > 1; }, 10000));
  ASSERT_TRUE(features.at(1).at(0).toBool()) << features.at(1).at(1).toString().toStdString();
  const QString applied = "aravis:Fake_1?pixel_format=Mono8&roi=16,8,320,240&exposure_us=2500&gain=3&fps=25&fake=1";
  EXPECT_EQ(d->source(), applied);
  // What the camera reported after the apply.
  const mtp::GenicamFeatures& f = d->featuresPanel()->features();
  EXPECT_DOUBLE_EQ(f.exposureUs.value, 2500);
  EXPECT_DOUBLE_EQ(f.roiWidth.value, 320);
  EXPECT_EQ(f.pixelFormat.value, "Mono8");

  // Test grabs a frame of that region.
  QSignalSpy tested(d, &mtp::CameraDialog::testFinished);
  d->test();
  ASSERT_TRUE(QTest::qWaitFor([&] { return tested.count() > 0; }, 10000));
  ASSERT_TRUE(tested.at(0).at(0).toBool()) << d->resultText().toStdString();
  EXPECT_EQ(d->testFrame().size(), QSize(320, 240));

  QTest::mouseClick(child<QPushButton>(*d, "cameraUse"), Qt::LeftButton);
  EXPECT_EQ(w.cameraSource(), applied);

  // The profile stores them under hardware.camera_options, and reads them back.
  const auto file = std::filesystem::temp_directory_path() /
                    ("mtp-camdlg-" + std::to_string(QCoreApplication::applicationPid()) + ".json");
  ASSERT_TRUE(w.saveProfileAs(QString::fromStdString(file.string())));
  {
    QFile in(QString::fromStdString(file.string()));
    ASSERT_TRUE(in.open(QIODevice::ReadOnly));
    const auto doc = nlohmann::json::parse(in.readAll().toStdString());
    EXPECT_EQ(doc["hardware"]["camera"], "aravis:Fake_1?fake=1");
    EXPECT_EQ(doc["hardware"]["camera_options"],
              (nlohmann::json{{"pixel_format", "Mono8"},
                              {"roi", {{"x", 16}, {"y", 8}, {"width", 320}, {"height", 240}}},
                              {"exposure_us", 2500.0},
                              {"gain", 3.0},
                              {"frame_rate_hz", 25.0}}));
  }
  w.setCameraSource("");
  QString error;
  ASSERT_TRUE(w.loadProfile(QString::fromStdString(file.string()), &error)) << error.toStdString();
  EXPECT_EQ(w.cameraSource(), applied);
  std::filesystem::remove(file);

  // The run opens the camera with them: its frames are the 320 × 240 region.
  ASSERT_TRUE(w.runPanel()->selectPath("line"));
  std::shared_ptr<const mtp::LiveFrame> frame;
  QObject::connect(w.controller(), &mtp::RunController::liveFrame,
                   [&](const std::shared_ptr<const mtp::LiveFrame>& lf) { frame = lf; });
  ASSERT_TRUE(w.startRun(&error)) << error.toStdString();
  ASSERT_TRUE(QTest::qWaitFor([&] { return !w.controller()->connecting(); }, 10000));
  ASSERT_NE(w.controller()->session(), nullptr);
  EXPECT_TRUE(w.controller()->session()->hardwareCamera());
  ASSERT_TRUE(QTest::qWaitFor([&] { return frame != nullptr; }, 10000));
  EXPECT_NE(frame->source.find("GenICam Aravis Fake"), std::string::npos) << frame->source;
  EXPECT_NE(frame->source.find("320×240"), std::string::npos) << frame->source;
  w.controller()->stop();
  ASSERT_TRUE(QTest::qWaitFor([&] { return !w.controller()->active(); }, 10000));
}

TEST(CameraDialog, ACameraThatRefusesOrIsNotThereSaysWhyAndKeepsTheSource) {
  mtp::CameraDialog d("");
  d.show();
  QSignalSpy features(&d, &mtp::CameraDialog::genicamFeaturesDone);
  // Below the camera's 10 µs: refused by the camera (range checked), the source as it was.
  const QString low = "aravis:Fake_1?exposure_us=5&fake=1";
  d.setSource(low);
  d.readGenicamFeatures();
  ASSERT_TRUE(QTest::qWaitFor([&] { return features.count() > 0; }, 10000));
  EXPECT_FALSE(features.at(0).at(0).toBool());
  EXPECT_TRUE(d.genicamStatus().contains("exposure")) << d.genicamStatus().toStdString();
  EXPECT_EQ(d.source(), low);
  EXPECT_FALSE(d.featuresPanel()->hasFeatures());
  EXPECT_FALSE(child<QPushButton>(d, "genicamApply")->isEnabled());

  d.setSource("aravis:NoSuchCamera-3");
  d.readGenicamFeatures();
  ASSERT_TRUE(QTest::qWaitFor([&] { return features.count() > 1; }, 10000));
  EXPECT_FALSE(features.at(1).at(0).toBool());
  EXPECT_TRUE(d.genicamStatus().contains("aravis:NoSuchCamera-3")) << d.genicamStatus().toStdString();
  EXPECT_TRUE(d.genicamStatus().contains("no such camera")) << d.genicamStatus().toStdString();

  // A source that is not a GenICam camera has nothing to read.
  d.setSource("/dev/video0");
  EXPECT_FALSE(child<QPushButton>(d, "genicamRead")->isEnabled());
  d.readGenicamFeatures();
  EXPECT_TRUE(d.genicamStatus().contains("not a GenICam camera"));

  // Only the USB bus (no sockets): on a machine without a USB3 Vision camera the list is empty and
  // says where to look.
  d.setSearch({.gigeVision = false, .usb3Vision = true, .fake = false});
  QSignalSpy usb(&d, &mtp::CameraDialog::genicamListed);
  d.listGenicamCameras();
  ASSERT_TRUE(QTest::qWaitFor([&] { return usb.count() > 0; }, 10000));
  const int found = usb.at(0).at(0).toInt();
  EXPECT_EQ(child<QListWidget>(d, "genicamCameras")->count(), found);
  if (found == 0) {
    EXPECT_TRUE(d.genicamStatus().contains("no GenICam camera found")) << d.genicamStatus().toStdString();
  }

  // Nothing ticked: nothing asked.
  d.setSearch({.gigeVision = false, .usb3Vision = false, .fake = false});
  QSignalSpy listed(&d, &mtp::CameraDialog::genicamListed);
  d.listGenicamCameras();
  ASSERT_EQ(listed.count(), 1);
  EXPECT_EQ(listed.at(0).at(0).toInt(), 0);
  EXPECT_FALSE(d.genicamBusy());
  EXPECT_TRUE(waitIdle(d));
}

#else

TEST(CameraDialog, WithoutAravisListingSaysSo) {
  mtp::CameraDialog d("");
  QSignalSpy listed(&d, &mtp::CameraDialog::genicamListed);
  d.listGenicamCameras();
  ASSERT_EQ(listed.count(), 1);
  EXPECT_TRUE(d.genicamStatus().contains("MTP_WITH_ARAVIS"));
  EXPECT_FALSE(child<QPushButton>(d, "genicamList")->isEnabled());
}

#endif

TEST(GenicamFeaturesPanel, TurnsTheEditorsIntoSettingsWithinTheCamerasFeatures) {
  mtp::GenicamFeaturesPanel p;
  mtp::AravisCameraSettings base;
  base.packetSizeBytes = 8192;
  EXPECT_FALSE(p.settings(base).exposureUs);  // nothing read: nothing set
  mtp::GenicamFeatures f;
  f.exposureUs = {true, "ExposureTime", 1000, 20, 50000, 0, "µs"};
  f.gain = {true, "Gain", 2, 0, 24, 0.1, "dB"};
  f.frameRateHz = {true, "AcquisitionFrameRate", 30, 1, 120, 0, "Hz"};
  f.roiX = {true, "OffsetX", 0, 0, 1024, 4, "px"};
  f.roiY = {true, "OffsetY", 0, 0, 768, 2, "px"};
  f.roiWidth = {true, "Width", 1024, 64, 2048, 4, "px"};
  f.roiHeight = {true, "Height", 768, 64, 1536, 2, "px"};
  f.pixelFormat = {true, "PixelFormat", "Mono12", {"Mono8", "Mono12", "BayerRG8"}};
  f.trigger = {true, "TriggerMode", "free", {"free", "Line0", "Line1", "software"}};
  p.setFeatures(f);
  auto* gain = child<QDoubleSpinBox>(p, "genicamGain");
  EXPECT_EQ(gain->suffix(), " dB");
  EXPECT_DOUBLE_EQ(gain->singleStep(), 0.1);
  EXPECT_EQ(gain->decimals(), 1);
  EXPECT_EQ(child<QSpinBox>(p, "genicamRoiWidth")->singleStep(), 4);
  mtp::AravisCameraSettings s = p.settings(base);
  EXPECT_EQ(s.packetSizeBytes, 8192);  // the source's other settings stay
  EXPECT_EQ(s.exposureUs, 1000);
  EXPECT_EQ(s.gain, 2);
  EXPECT_EQ(s.frameRateHz, 30);
  EXPECT_EQ(s.roiWidth, 1024);
  EXPECT_EQ(s.pixelFormat, "Mono12");
  EXPECT_EQ(s.trigger, mtp::TriggerMode::FreeRun);
  // A colour format is offered but not selectable; a triggered camera has no frame rate to set.
  auto* format = child<QComboBox>(p, "genicamPixelFormat");
  format->setCurrentIndex(format->findData("BayerRG8"));
  child<QComboBox>(p, "genicamTrigger")->setCurrentText("Line1");
  EXPECT_FALSE(child<QDoubleSpinBox>(p, "genicamFrameRate")->isEnabled());
  s = p.settings(base);
  EXPECT_EQ(s.trigger, mtp::TriggerMode::Hardware);
  EXPECT_EQ(s.triggerLine, "Line1");
  EXPECT_FALSE(s.frameRateHz);
  EXPECT_TRUE(s.pixelFormat.empty()) << s.pixelFormat;
  // A camera without a gain: its editor is off and the setting is left alone.
  f.gain = {};
  p.setFeatures(f);
  EXPECT_FALSE(gain->isEnabled());
  EXPECT_FALSE(p.settings(base).gain);
}

}  // namespace
