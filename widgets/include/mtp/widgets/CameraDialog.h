#pragma once
// Hardware → Camera…: choose the camera the run's vision role captures from — an OpenCV device
// index, a stream URL, a video file, a folder of frames, a GStreamer pipeline (gst:…) or a GenICam
// camera (aravis:…; hw/CameraSource.h) — or the built-in synthetic camera. "Test" opens the source
// and grabs one frame on a worker thread (opening a device or a stream may take seconds; the GUI
// never waits) and shows the frame or the error.
//
// GenICam: "List GenICam cameras" asks Aravis for the cameras it finds (GigE Vision discovery
// broadcasts on every interface: only when pressed, never at start-up); picking one fills the
// source (aravis:<id>, a GigE camera by its address) and reads its features. The features panel
// (GenicamFeaturesPanel) edits exposure, gain, region, frame rate, pixel format and trigger within
// the camera's limits; "Apply to camera" sets them on the camera, reads back what it runs with and
// writes that into the source's settings, which the run opens the camera with and the profile
// stores (hardware.camera_options). Listing, reading and applying run on worker threads, one at a
// time, with a busy bar. GUI thread.

#include <QDialog>
#include <QImage>
#include <QString>
#include <functional>

#include "mtp/hw/AravisCamera.h"

class QCheckBox;
class QLabel;
class QLineEdit;
class QListWidget;
class QProgressBar;
class QPushButton;

namespace mtp {

class GenicamFeaturesPanel;
class ImageView;

/// Camera source chooser with a Test button and the GenICam camera list and features.
class CameraDialog : public QDialog {
  Q_OBJECT
 public:
  /// `current`: the source in use ("" = synthetic camera).
  explicit CameraDialog(const QString& current, QWidget* parent = nullptr);
  ~CameraDialog() override;

  QString source() const;
  void setSource(const QString& source);
  /// The text under the preview: the last test's result or error.
  QString resultText() const;
  /// Frame of the last successful test (null otherwise).
  const QImage& testFrame() const { return testFrame_; }
  bool testRunning() const { return testing_; }
  /// A GenICam list, read or apply is running.
  bool genicamBusy() const { return genicamBusy_; }
  /// The GenICam line's last message (cameras found, features read or applied, or the error).
  QString genicamStatus() const;
  GenicamFeaturesPanel* featuresPanel() const { return features_; }
  /// Which interfaces List asks (the dialog's check boxes; default: GigE Vision and USB3 Vision).
  void setSearch(const GenicamSearch& search);
  GenicamSearch search() const;

 public slots:
  /// Opens the source off the GUI thread and grabs one frame; testFinished() when done.
  void test();
  /// Lists the GenICam cameras off the GUI thread; genicamListed() when done.
  void listGenicamCameras();
  /// Reads the features of the source's GenICam camera (with the source's settings applied).
  void readGenicamFeatures();
  /// Sets the panel's features on the source's camera, reads them back and puts them in the source.
  void applyGenicamFeatures();

 signals:
  /// The user chose a camera ("" = back to the synthetic camera).
  void sourceChosen(const QString& source);
  void testFinished(bool ok, const QString& message);
  /// The list finished: `count` cameras (0 with `message` saying why when none or on error).
  void genicamListed(int count, const QString& message);
  /// A read or an apply finished.
  void genicamFeaturesDone(bool ok, const QString& message);

 private:
  void onTestResult(const QString& source, bool ok, const QString& message, const QImage& frame);
  /// Runs `work` on a worker thread; the function it returns then runs on the GUI thread (if the
  /// dialog still exists).
  void runGenicam(const QString& busy, std::function<std::function<void(CameraDialog&)>()> work);
  void featuresJob(const QString& source, bool apply);
  void setGenicamBusy(bool busy);
  QLineEdit* edit_;
  QPushButton* testButton_;
  QLabel* result_;
  ImageView* preview_;
  QImage testFrame_;
  bool testing_ = false;
  class QThread* worker_ = nullptr;
  QPushButton *listButton_, *readButton_, *applyButton_;
  QCheckBox *searchGige_, *searchUsb_, *searchFake_;
  QProgressBar* busyBar_;
  QListWidget* cameras_;
  QLabel* genicamStatus_;
  GenicamFeaturesPanel* features_;
  bool genicamBusy_ = false;
};

}  // namespace mtp
