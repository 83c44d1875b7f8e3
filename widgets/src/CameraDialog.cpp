#include "mtp/widgets/CameraDialog.h"

#include <QCheckBox>
#include <QCoreApplication>
#include <QDialogButtonBox>
#include <QFileDialog>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QListWidget>
#include <QPointer>
#include <QProgressBar>
#include <QPushButton>
#include <QThread>
#include <QVBoxLayout>

#include "mtp/hw/CameraSource.h"
#include "mtp/hw/GenicamControl.h"
#include "mtp/hw/GenicamSource.h"
#include "mtp/hw/HwErrc.h"
#include "mtp/widgets/EStopBanner.h"
#include "mtp/widgets/EStopState.h"
#include "mtp/widgets/GenicamFeaturesPanel.h"
#include "mtp/widgets/ImageView.h"

namespace mtp {

CameraDialog::CameraDialog(const QString& current, QWidget* parent) : QDialog(parent) {
  setObjectName("cameraDialog");
  setWindowTitle(tr("Camera"));
  auto* intro = new QLabel(tr("Camera for the run's vision: an OpenCV device index (0, 1, …), a stream URL "
                              "(rtsp://…, http://…), a video file, a folder of frames, a GStreamer pipeline "
                              "(gst:…) or a GenICam camera (aravis:ADDRESS?settings). Empty = the built-in "
                              "synthetic camera. The stage stays simulated."),
                           this);
  intro->setWordWrap(true);
  edit_ = new QLineEdit(current, this);
  edit_->setObjectName("cameraSource");
  edit_->setPlaceholderText(
      tr("0  |  rtsp://host/stream  |  /path/video.avi  |  /path/frames/  |  aravis:192.168.1.20"));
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

  // GenICam: the list on request, the features of the chosen camera.
  auto* genicam = new QGroupBox(tr("GenICam cameras (GigE Vision, USB3 Vision)"), this);
  listButton_ = new QPushButton(tr("&List GenICam cameras"), genicam);
  listButton_->setObjectName("genicamList");
  listButton_->setToolTip(tr("Asks every network interface (GigE Vision discovery broadcast) and the USB bus"));
  searchGige_ = new QCheckBox(tr("&GigE Vision (broadcast)"), genicam);
  searchGige_->setObjectName("genicamSearchGige");
  searchGige_->setChecked(true);
  searchUsb_ = new QCheckBox(tr("&USB3 Vision"), genicam);
  searchUsb_->setObjectName("genicamSearchUsb");
  searchUsb_->setChecked(true);
  searchFake_ = new QCheckBox(tr("Aravis' &simulated camera"), genicam);
  searchFake_->setObjectName("genicamSearchFake");
  searchFake_->setToolTip(tr("Aravis' in-process Fake camera: a GenICam camera with a test pattern, no hardware"));
  busyBar_ = new QProgressBar(genicam);
  busyBar_->setObjectName("genicamBusy");
  busyBar_->setRange(0, 0);  // busy: the cameras answer when they answer
  busyBar_->setMaximumHeight(12);
  busyBar_->setTextVisible(false);
  busyBar_->hide();
  cameras_ = new QListWidget(genicam);
  cameras_->setObjectName("genicamCameras");
  cameras_->setMaximumHeight(110);
  genicamStatus_ = new QLabel(tr("No list yet: nothing is asked until you press List."), genicam);
  genicamStatus_->setObjectName("genicamStatus");
  genicamStatus_->setWordWrap(true);
  genicamStatus_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  features_ = new GenicamFeaturesPanel(genicam);
  readButton_ = new QPushButton(tr("&Read features"), genicam);
  readButton_->setObjectName("genicamRead");
  applyButton_ = new QPushButton(tr("&Apply to camera"), genicam);
  applyButton_->setObjectName("genicamApply");
  auto* listRow = new QHBoxLayout;
  listRow->addWidget(listButton_);
  listRow->addStretch(1);
  auto* searchRow = new QHBoxLayout;
  for (QCheckBox* c : {searchGige_, searchUsb_, searchFake_}) searchRow->addWidget(c);
  searchRow->addStretch(1);
  auto* featureButtons = new QHBoxLayout;
  featureButtons->addStretch(1);
  featureButtons->addWidget(readButton_);
  featureButtons->addWidget(applyButton_);
  auto* g = new QVBoxLayout(genicam);
  g->addLayout(listRow);
  g->addLayout(searchRow);
  g->addWidget(busyBar_);
  g->addWidget(cameras_);
  g->addWidget(genicamStatus_);
  g->addWidget(features_);
  g->addLayout(featureButtons);
  g->addStretch(1);

  auto* buttons = new QDialogButtonBox(this);
  auto* use = buttons->addButton(tr("Use this camera"), QDialogButtonBox::AcceptRole);
  use->setObjectName("cameraUse");
  auto* sim = buttons->addButton(tr("Use simulation"), QDialogButtonBox::ResetRole);
  sim->setObjectName("cameraUseSimulation");
  buttons->addButton(QDialogButtonBox::Cancel);

  auto* left = new QVBoxLayout;
  left->addLayout(row);
  left->addWidget(preview_, 1);
  left->addWidget(result_);
  auto* columns = new QHBoxLayout;
  columns->addLayout(left, 1);
  columns->addWidget(genicam);
  auto* layout = new QVBoxLayout(this);
  // The application's e-stop works and shows here too (F1 as well).
  layout->addWidget(new EStopBanner(EStopState::application(), tr("camera dialog"), Qt::Horizontal, this));
  layout->addWidget(intro);
  layout->addLayout(columns, 1);
  layout->addWidget(buttons);
  setGenicamBusy(false);

  connect(browse, &QPushButton::clicked, this, [this] {
    const QString f = QFileDialog::getOpenFileName(this, tr("Video file"), QString(),
                                                   tr("Videos (*.avi *.mp4 *.mkv *.mov);;All files (*)"));
    if (!f.isEmpty()) edit_->setText(f);
  });
  connect(testButton_, &QPushButton::clicked, this, &CameraDialog::test);
  connect(listButton_, &QPushButton::clicked, this, &CameraDialog::listGenicamCameras);
  connect(readButton_, &QPushButton::clicked, this, &CameraDialog::readGenicamFeatures);
  connect(applyButton_, &QPushButton::clicked, this, &CameraDialog::applyGenicamFeatures);
  // Picking a camera (a click, or Enter on it) names it and reads its features.
  auto pick = [this](QListWidgetItem* item) {
    if (genicamBusy_ || item == nullptr) return;
    edit_->setText(item->data(Qt::UserRole).toString());
    readGenicamFeatures();
  };
  connect(cameras_, &QListWidget::itemClicked, this, pick);
  connect(cameras_, &QListWidget::itemActivated, this, pick);
  // Another source: the features shown belong to the old one.
  connect(edit_, &QLineEdit::textEdited, this, [this] { features_->clear(); });
  connect(edit_, &QLineEdit::textChanged, this, [this] { setGenicamBusy(genicamBusy_); });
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

// A test or a GenICam job still running finishes on its own thread and deletes itself; its result
// goes nowhere (the QPointer in test() and runGenicam()).
CameraDialog::~CameraDialog() = default;

QString CameraDialog::source() const { return edit_->text().trimmed(); }
void CameraDialog::setSource(const QString& s) {
  features_->clear();
  edit_->setText(s);
}
QString CameraDialog::resultText() const { return result_->text(); }
QString CameraDialog::genicamStatus() const { return genicamStatus_->text(); }
void CameraDialog::setSearch(const GenicamSearch& s) {
  searchGige_->setChecked(s.gigeVision);
  searchUsb_->setChecked(s.usb3Vision);
  searchFake_->setChecked(s.fake);
}
GenicamSearch CameraDialog::search() const {
  return {searchGige_->isChecked(), searchUsb_->isChecked(), searchFake_->isChecked()};
}

void CameraDialog::setGenicamBusy(bool busy) {
  genicamBusy_ = busy;
  busyBar_->setVisible(busy);
  const bool available = genicamAvailable();
  listButton_->setEnabled(!busy && available);
  for (QCheckBox* c : {searchGige_, searchUsb_, searchFake_}) c->setEnabled(!busy && available);
  cameras_->setEnabled(!busy);
  const bool genicamSource = source().startsWith("aravis:");
  readButton_->setEnabled(!busy && available && genicamSource);
  applyButton_->setEnabled(!busy && available && genicamSource && features_->hasFeatures());
  features_->setEnabled(!busy);
}

void CameraDialog::runGenicam(const QString& busy, std::function<std::function<void(CameraDialog&)>()> work) {
  if (genicamBusy_) return;
  setGenicamBusy(true);
  genicamStatus_->setText(busy);
  QPointer<CameraDialog> self(this);
  QThread* t = QThread::create([self, work = std::move(work)] {
    // Worker thread: only `work` (which touches no widget); the answer goes to the GUI thread.
    auto done = work();
    QMetaObject::invokeMethod(
        qApp,
        [self, done] {
          if (!self) return;
          self->setGenicamBusy(false);
          done(*self);
          self->setGenicamBusy(false);
        },
        Qt::QueuedConnection);
  });
  connect(t, &QThread::finished, t, &QObject::deleteLater);
  t->start();
}

void CameraDialog::listGenicamCameras() {
  if (!genicamAvailable()) {
    genicamStatus_->setText(QString::fromStdString(mtp::listGenicamCameras().error().message));
    emit genicamListed(0, genicamStatus_->text());
    return;
  }
  const GenicamSearch where = search();
  if (!where.gigeVision && !where.usb3Vision && !where.fake) {
    genicamStatus_->setText(tr("tick at least one of GigE Vision, USB3 Vision or the simulated camera"));
    emit genicamListed(0, genicamStatus_->text());
    return;
  }
  QStringList asked;
  if (where.gigeVision) asked << tr("the network interfaces");
  if (where.usb3Vision) asked << tr("the USB bus");
  if (where.fake) asked << tr("Aravis' simulated camera");
  runGenicam(tr("asking %1 for GenICam cameras …").arg(asked.join(", ")), [where] {
    auto found = mtp::listGenicamCameras(where);
    return std::function<void(CameraDialog&)>([found](CameraDialog& d) {
      d.cameras_->clear();
      if (!found.ok()) {
        d.genicamStatus_->setText(QString::fromStdString(found.error().message));
        emit d.genicamListed(0, d.genicamStatus_->text());
        return;
      }
      for (const AravisDeviceInfo& c : *found) {
        const QString src = QString::fromStdString(genicamSourceFor(c));
        auto* item = new QListWidgetItem(QStringLiteral("%1 %2 (%3) — %4")
                                             .arg(QString::fromStdString(c.vendor), QString::fromStdString(c.model),
                                                  QString::fromStdString(c.protocol), src),
                                         d.cameras_);
        item->setData(Qt::UserRole, src);
        item->setToolTip(QString::fromStdString("id " + c.id + ", serial " + c.serial +
                                                (c.address.empty() ? "" : ", address " + c.address)));
      }
      const int n = static_cast<int>(found->size());
      d.genicamStatus_->setText(
          n == 0 ? tr("no GenICam camera found (GigE Vision cameras answer on the local networks — check the cable, "
                      "the interface's address and the firewall; USB3 Vision ones need access to the USB device)")
                 : (n == 1 ? tr("1 camera found: pick it to read its features")
                           : tr("%1 cameras found: pick one to read its features").arg(n)));
      emit d.genicamListed(n, d.genicamStatus_->text());
    });
  });
}

void CameraDialog::readGenicamFeatures() { featuresJob(source(), false); }

void CameraDialog::applyGenicamFeatures() {
  const QString src = source();
  auto parsed = src.startsWith("aravis:") ? parseGenicamSource(src.mid(7).toStdString())
                                          : Result<GenicamSource>(Error{HwErrc::CameraSource, "not an aravis: source"});
  if (!parsed.ok() || !features_->hasFeatures()) {
    genicamStatus_->setText(parsed.ok() ? tr("read the camera's features first")
                                        : QString::fromStdString(parsed.error().message));
    emit genicamFeaturesDone(false, genicamStatus_->text());
    return;
  }
  parsed->settings = features_->settings(parsed->settings);
  featuresJob(QStringLiteral("aravis:") + QString::fromStdString(formatGenicamSource(*parsed)), true);
}

void CameraDialog::featuresJob(const QString& src, bool apply) {
  if (!src.startsWith("aravis:")) {
    genicamStatus_->setText(tr("'%1' is not a GenICam camera (aravis:ADDRESS)").arg(src));
    emit genicamFeaturesDone(false, genicamStatus_->text());
    return;
  }
  const std::string s = src.toStdString();
  runGenicam(apply ? tr("setting the features on %1 …").arg(src) : tr("reading the features of %1 …").arg(src),
             [s, src, apply] {
               auto f = genicamFeatures(s);
               return std::function<void(CameraDialog&)>([f, src, apply](CameraDialog& d) {
                 if (!f.ok()) {
                   d.genicamStatus_->setText(QString::fromStdString(f.error().message));
                   emit d.genicamFeaturesDone(false, d.genicamStatus_->text());
                   return;
                 }
                 d.features_->setFeatures(*f);
                 if (apply) {
                   // The source gets what the camera runs with (its increments may have rounded).
                   auto g = parseGenicamSource(src.mid(7).toStdString());
                   if (g.ok()) {
                     g->settings = d.features_->settings(g->settings);
                     d.edit_->setText(QStringLiteral("aravis:") + QString::fromStdString(formatGenicamSource(*g)));
                   }
                 }
                 d.genicamStatus_->setText(apply ? tr("applied: the camera runs with these; the source holds them "
                                                      "(Use this camera, then save the profile)")
                                                 : tr("features of %1").arg(src));
                 emit d.genicamFeaturesDone(true, d.genicamStatus_->text());
               });
             });
}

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
