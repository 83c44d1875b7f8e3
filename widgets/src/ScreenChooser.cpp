#include "mtp/widgets/ScreenChooser.h"

#include <QComboBox>
#include <QGuiApplication>
#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QScreen>
#include <QTimer>
#include <QVBoxLayout>

namespace mtp {

ScreenChooser::ScreenChooser(QWidget* parent) : QWidget(parent) {
  combo_ = new QComboBox(this);
  combo_->setObjectName("screenCombo");
  // The descriptions are long ("1: HDMI-1 — 1920×1080 px @ 60.0 Hz (dpr 1)"): the combo shrinks
  // with its dock (full text in the drop-down) so that the window fits 1280 px.
  combo_->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
  combo_->setMinimumContentsLength(12);
  identifyButton_ = new QPushButton(tr("Identify"), this);
  showButton_ = new QPushButton(tr("Show target"), this);
  showButton_->setObjectName("showTargetButton");
  hideButton_ = new QPushButton(tr("Hide"), this);
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  auto* top = new QHBoxLayout;
  top->addWidget(new QLabel(tr("Target screen:"), this));
  top->addWidget(combo_, 1);
  auto* buttons = new QHBoxLayout;
  buttons->addWidget(identifyButton_);
  buttons->addWidget(showButton_);
  buttons->addWidget(hideButton_);
  buttons->addStretch(1);
  layout->addLayout(top);
  layout->addLayout(buttons);
  connect(identifyButton_, &QPushButton::clicked, this, [this] { identify(); });
  connect(showButton_, &QPushButton::clicked, this, [this] { emit showTargetRequested(selectedScreen()); });
  connect(hideButton_, &QPushButton::clicked, this, &ScreenChooser::hideTargetRequested);
  connect(qGuiApp, &QGuiApplication::screenAdded, this, &ScreenChooser::refresh);
  connect(qGuiApp, &QGuiApplication::screenRemoved, this,
          [this] { QTimer::singleShot(0, this, &ScreenChooser::refresh); });
  refresh();
}

QString ScreenChooser::describe(const QScreen* s) {
  const qreal dpr = s->devicePixelRatio();
  const QSize px = s->geometry().size() * dpr;
  return QStringLiteral("%1 — %2×%3 px @ %4 Hz (dpr %5)")
      .arg(s->name().isEmpty() ? QStringLiteral("screen") : s->name())
      .arg(px.width())
      .arg(px.height())
      .arg(s->refreshRate(), 0, 'f', 1)
      .arg(dpr, 0, 'g', 3);
}

void ScreenChooser::refresh() {
  const QString previous = combo_->currentData().toString();
  combo_->clear();
  const auto screens = QGuiApplication::screens();
  for (int i = 0; i < screens.size(); ++i) {
    combo_->addItem(QStringLiteral("%1: %2").arg(i + 1).arg(describe(screens[i])), screens[i]->name());
  }
  // Default: a secondary screen if there is one (the LCD), else the primary.
  int index = combo_->findData(previous);
  if (index < 0) index = screens.size() > 1 ? 1 : 0;
  combo_->setCurrentIndex(index);
  showButton_->setEnabled(!screens.isEmpty());
}

QScreen* ScreenChooser::selectedScreen() const {
  const auto screens = QGuiApplication::screens();
  const int i = combo_->currentIndex();
  return (i >= 0 && i < screens.size()) ? screens[i] : QGuiApplication::primaryScreen();
}

void ScreenChooser::selectScreen(const QScreen* screen) {
  const int i = int(QGuiApplication::screens().indexOf(const_cast<QScreen*>(screen)));
  if (i >= 0) combo_->setCurrentIndex(i);
}

int ScreenChooser::screenCount() const { return combo_->count(); }

void ScreenChooser::identify(int ms) {
  const auto screens = QGuiApplication::screens();
  for (int i = 0; i < screens.size(); ++i) {
    auto* flash = new QLabel(QStringLiteral("%1\n%2").arg(i + 1).arg(describe(screens[i])), nullptr,
                             Qt::Window | Qt::FramelessWindowHint | Qt::WindowStaysOnTopHint);
    flash->setAttribute(Qt::WA_DeleteOnClose);
    flash->setAlignment(Qt::AlignCenter);
    flash->setStyleSheet("QLabel { background: #d98c00; color: black; font-size: 28pt; font-weight: bold; }");
    flash->setScreen(screens[i]);
    const QRect g = screens[i]->geometry();
    flash->setGeometry(QRect(g.center() - QPoint(300, 100), QSize(600, 200)));
    flash->show();
    QTimer::singleShot(ms, flash, &QWidget::close);
  }
}

}  // namespace mtp
