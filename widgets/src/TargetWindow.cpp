#include "mtp/widgets/TargetWindow.h"

#include <QGuiApplication>
#include <QKeyEvent>
#include <QPainter>
#include <QTimer>
#include <QWindow>

namespace mtp {

TargetWindow::TargetWindow(QWidget* parent) : QWidget(parent, Qt::Window | Qt::FramelessWindowHint) {
  setObjectName("targetWindow");
  setWindowTitle(tr("MTP target"));
  setAttribute(Qt::WA_OpaquePaintEvent);
  setAttribute(Qt::WA_NoSystemBackground);
  updateCursor();
  connect(qGuiApp, &QGuiApplication::screenRemoved, this, &TargetWindow::onScreenRemoved);
  connect(qGuiApp, &QGuiApplication::screenAdded, this, &TargetWindow::updateCursor);
}

void TargetWindow::updateCursor() {
  setCursor(QGuiApplication::screens().size() > 1 ? Qt::BlankCursor : Qt::ArrowCursor);
}

bool TargetWindow::cursorHidden() const { return cursor().shape() == Qt::BlankCursor; }

void TargetWindow::showOn(QScreen* screen) {
  if (!screen) screen = QGuiApplication::primaryScreen();
  screen_ = screen;
  if (isVisible()) hide();
  setScreen(screen);
  setGeometry(screen->geometry());
  showFullScreen();
  if (windowHandle()) windowHandle()->setScreen(screen);
  updateCursor();
  activateWindow();  // the keys (Esc closes, B blanks) reach it at once
  raise();
}

void TargetWindow::setTargetImage(const QImage& image) {
  image_ = image;
  newImage_ = true;
  update();
}

void TargetWindow::setBlank(bool blank) {
  blank_ = blank;
  update();
}

void TargetWindow::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.fillRect(rect(), Qt::black);
  // Logical → device scale of this paint (the screen's devicePixelRatio, or a render target's):
  // undo it so that one image pixel lands on exactly one device pixel, without smoothing.
  lastDpr_ = p.deviceTransform().m11();
  if (!blank_ && !image_.isNull() && lastDpr_ > 0) {
    p.setWorldTransform(QTransform::fromScale(1.0 / lastDpr_, 1.0 / lastDpr_));
    p.setRenderHint(QPainter::SmoothPixmapTransform, false);
    p.drawImage(QPointF(0, 0), image_);
  }
  ++paintCount_;
  if (newImage_) {
    newImage_ = false;
    emit imagePainted();
  }
}

void TargetWindow::keyPressEvent(QKeyEvent* e) {
  if (e->key() == Qt::Key_B) {
    setBlank(!blank_);
  } else if (e->key() == Qt::Key_Escape) {
    hide();  // Show target brings it back
  } else {
    QWidget::keyPressEvent(e);
  }
}

void TargetWindow::onScreenRemoved(QScreen* screen) {
  if (screen != screen_.data() && screen_) return;
  const QString lost = screen ? screen->name() : tr("(unknown)");
  QScreen* fallback = nullptr;
  for (QScreen* s : QGuiApplication::screens()) {
    if (s != screen) {
      fallback = QGuiApplication::primaryScreen() != screen ? QGuiApplication::primaryScreen() : s;
      break;
    }
  }
  screen_ = fallback;
  QTimer::singleShot(0, this, &TargetWindow::updateCursor);  // once the screen list has changed
  if (fallback && isVisible()) {
    setScreen(fallback);
    setGeometry(fallback->geometry());
    showFullScreen();
  }
  emit screenLost(lost, fallback);
}

}  // namespace mtp
