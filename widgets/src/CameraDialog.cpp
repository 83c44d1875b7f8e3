#include "mtp/widgets/CameraDialog.h"

#include <QCoreApplication>
#include <QDialogButtonBox>
#include <QFileDialog>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPointer>
#include <QPushButton>
#include <QThread>
#include <QVBoxLayout>

#include "mtp/hw/CameraSource.h"
#include "mtp/widgets/EStopBanner.h"
#include "mtp/widgets/EStopState.h"
#include "mtp/widgets/ImageView.h"

namespace mtp {

CameraDialog::CameraDialog(const QString& current, QWidget* parent) : QDialog(parent) {
  setObjectName("cameraDialog");
  setWindowTitle(tr("Camera"));
  auto* intro = new QLabel(tr("Camera for the run's vision: an OpenCV device index (0, 1, …), a stream URL "
                              "(rtsp://…, http://…), a video file or a folder of frames. Empty = the built-in "
                              "synthetic camera. The stage stays simulated."),
                           this);
  intro->setWordWrap(true);
  edit_ = new QLineEdit(current, this);
  edit_->setObjectName("cameraSource");
  edit_->setPlaceholderText(tr("0  |  rtsp://host/stream  |  /path/video.avi  |  /path/frames/"));
  auto* browse = new QPushButton(tr("File…"), this);
  testButton_ = new QPushButton(tr("Test"), this);
  testButton_->setObjectName("cameraTest");
  auto* row = new QHBoxLayout;
  row->addWidget(edit_, 1);
  row->addWidget(browse);
  row->addWidget(testButton_);
  preview_ = new ImageView(this);
  preview_->setObjectName("cameraTestPreview");
  preview_->setMinimumSize(320, 240);
  result_ = new QLabel(tr("Test grabs one frame from the source."), this);
  result_->setObjectName("cameraTestResult");
  result_->setWordWrap(true);
  result_->setTextInteractionFlags(Qt::TextSelectableByMouse);

  auto* buttons = new QDialogButtonBox(this);
  auto* use = buttons->addButton(tr("Use this camera"), QDialogButtonBox::AcceptRole);
  use->setObjectName("cameraUse");
  auto* sim = buttons->addButton(tr("Use simulation"), QDialogButtonBox::ResetRole);
  sim->setObjectName("cameraUseSimulation");
  buttons->addButton(QDialogButtonBox::Cancel);

  auto* layout = new QVBoxLayout(this);
  // The application's e-stop works and shows here too (F1 as well).
  layout->addWidget(new EStopBanner(EStopState::application(), tr("camera dialog"), Qt::Horizontal, this));
  layout->addWidget(intro);
  layout->addLayout(row);
  layout->addWidget(preview_, 1);
  layout->addWidget(result_);
  layout->addWidget(buttons);

  connect(browse, &QPushButton::clicked, this, [this] {
    const QString f = QFileDialog::getOpenFileName(this, tr("Video file"), QString(),
                                                   tr("Videos (*.avi *.mp4 *.mkv *.mov);;All files (*)"));
    if (!f.isEmpty()) edit_->setText(f);
  });
  connect(testButton_, &QPushButton::clicked, this, &CameraDialog::test);
  connect(use, &QPushButton::clicked, this, [this] {
    // A source that is not even well formed is refused here, with the reason.
    const QString s = source();
    if (!s.isEmpty()) {
      auto kind = classifyCameraSource(s.toStdString());
      if (!kind.ok()) {
        result_->setText(QString::fromStdString(kind.error().message));
        return;
      }
    }
    emit sourceChosen(s);
    accept();
  });
  connect(sim, &QPushButton::clicked, this, [this] {
    emit sourceChosen(QString());
    accept();
  });
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
}

// A test still opening a device finishes on its own thread and deletes itself; its result goes
// nowhere (the QPointer in test()).
CameraDialog::~CameraDialog() = default;

QString CameraDialog::source() const { return edit_->text().trimmed(); }
void CameraDialog::setSource(const QString& s) { edit_->setText(s); }
QString CameraDialog::resultText() const { return result_->text(); }

void CameraDialog::test() {
  if (testing_) return;
  const QString src = source();
  if (src.isEmpty()) {
    onTestResult(src, false, tr("no source given: the run uses the synthetic camera"), {});
    return;
  }
  testing_ = true;
  testButton_->setEnabled(false);
  result_->setText(tr("opening %1 …").arg(src));
  QPointer<CameraDialog> self(this);
  const std::string s = src.toStdString();
  worker_ = QThread::create([self, s, src] {
    // Worker thread: open + one capture; the result is handed back to the GUI thread.
    bool ok = false;
    QString message;
    QImage image;
    auto cam = openCamera(s);
    if (!cam.ok()) {
      message = QString::fromStdString(cam.error().message);
    } else {
      auto f = (*cam)->capture(0);
      if (!f.ok()) {
        message = QString::fromStdString(f.error().message);
      } else {
        const cv::Mat& g = f->gray;
        image = QImage(g.data, g.cols, g.rows, int(g.step), QImage::Format_Grayscale8).copy();
        ok = true;
        message = QStringLiteral("%1: %2 × %3 px frame")
                      .arg(QString::fromStdString((*cam)->describe()))
                      .arg(g.cols)
                      .arg(g.rows);
      }
    }
    QMetaObject::invokeMethod(
        qApp,
        [self, src, ok, message, image] {
          if (self) self->onTestResult(src, ok, message, image);
        },
        Qt::QueuedConnection);
  });
  connect(worker_, &QThread::finished, worker_, &QObject::deleteLater);
  connect(worker_, &QObject::destroyed, this, [this] { worker_ = nullptr; });
  worker_->start();
}

void CameraDialog::onTestResult(const QString& src, bool ok, const QString& message, const QImage& frame) {
  testing_ = false;
  testButton_->setEnabled(true);
  testFrame_ = ok ? frame : QImage();
  if (ok) preview_->setImage(frame);
  result_->setText(ok ? tr("OK — %1").arg(message) : tr("camera '%1' not available: %2").arg(src, message));
  emit testFinished(ok, result_->text());
}

}  // namespace mtp
