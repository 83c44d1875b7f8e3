#pragma once
// Hardware → Camera…: choose the camera the run's vision role captures from — an OpenCV device
// index, a stream URL, a video file or a folder of frames (hw/CameraSource.h) — or the built-in
// synthetic camera. "Test" opens the source and grabs one frame on a worker thread (opening a
// device or a stream may take seconds; the GUI never waits) and shows the frame or the error.
// GUI thread.

#include <QDialog>
#include <QImage>
#include <QString>

class QLabel;
class QLineEdit;
class QPushButton;

namespace mtp {

class ImageView;

/// Camera source chooser with a Test button.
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

 public slots:
  /// Opens the source off the GUI thread and grabs one frame; testFinished() when done.
  void test();

 signals:
  /// The user chose a camera ("" = back to the synthetic camera).
  void sourceChosen(const QString& source);
  void testFinished(bool ok, const QString& message);

 private:
  void onTestResult(const QString& source, bool ok, const QString& message, const QImage& frame);
  QLineEdit* edit_;
  QPushButton* testButton_;
  QLabel* result_;
  ImageView* preview_;
  QImage testFrame_;
  bool testing_ = false;
  class QThread* worker_ = nullptr;
};

}  // namespace mtp
