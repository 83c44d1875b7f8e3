#include "mtp/widgets/JogPanel.h"

#include <QComboBox>
#include <QDoubleSpinBox>
#include <QEvent>
#include <QGridLayout>
#include <QKeyEvent>
#include <QLabel>
#include <QPushButton>
#include <QTimer>

namespace mtp {

namespace {

QDoubleSpinBox* spin(QWidget* parent, const char* name, double lo, double hi, int decimals, const QString& suffix) {
  auto* s = new QDoubleSpinBox(parent);
  s->setObjectName(name);
  s->setRange(lo, hi);
  s->setDecimals(decimals);
  s->setSuffix(suffix);
  s->setKeyboardTracking(false);
  s->setMinimumWidth(60);
  s->setSizePolicy(QSizePolicy::Preferred, QSizePolicy::Fixed);
  return s;
}

}  // namespace

JogPanel::JogPanel(QWidget* parent) : QWidget(parent) {
  setObjectName("jogPanel");
  setFocusPolicy(Qt::StrongFocus);  // the jog keys work while the panel has the focus
  setToolTip(keyHelp());
  releaseDelay_ = new QTimer(this);
  releaseDelay_->setSingleShot(true);
  releaseDelay_->setInterval(kReleaseDebounceMs);
  connect(releaseDelay_, &QTimer::timeout, this, &JogPanel::release);
  step_ = new QComboBox(this);
  step_->setObjectName("jogStep");
  step_->addItem(tr("continuous (hold)"), 0.0);
  for (double um : {0.1, 1.0, 10.0, 100.0, 1000.0}) step_->addItem(QStringLiteral("%1 µm").arg(um), um);
  step_->setCurrentIndex(0);
  step_->setToolTip(tr("continuous: move while held; a size: one ramped step per press (θ: size/10 in mrad)"));
  speed_ = spin(this, "jogSpeed", 1, 5000, 0, tr(" µm/s"));
  speed_->setValue(500);
  speed_->setToolTip(tr("jog speed of X and Y (ramped: full speed after %1 s)").arg(0.2));
  thetaSpeed_ = spin(this, "jogThetaSpeed", 0.1, 100, 1, tr(" mrad/s"));
  thetaSpeed_->setValue(5);
  thetaSpeed_->setToolTip(tr("jog speed of θ"));
  for (QDoubleSpinBox* s : {speed_, thetaSpeed_})
    connect(s, &QDoubleSpinBox::valueChanged, this, [this] { emit speedsChanged(speedUmS(), thetaSpeedMradS()); });

  auto* grid = new QGridLayout(this);
  grid->setContentsMargins(4, 4, 4, 4);
  struct Btn {
    const char* text;
    const char* name;
    Axis axis;
    int sign;
    int row;
    int col;
    const char* key;
  };
  const Btn buttons[] = {{"Y+ ↑", "jogYPlus", Axis::Y, +1, 0, 1, "Up"},
                         {"X− ←", "jogXMinus", Axis::X, -1, 1, 0, "Left"},
                         {"X+ →", "jogXPlus", Axis::X, +1, 1, 2, "Right"},
                         {"Y− ↓", "jogYMinus", Axis::Y, -1, 2, 1, "Down"},
                         {"θ+ PgUp", "jogThetaPlus", Axis::Theta, +1, 0, 3, "Page Up"},
                         {"θ− PgDn", "jogThetaMinus", Axis::Theta, -1, 2, 3, "Page Down"}};
  for (const Btn& b : buttons) {
    auto* button = new QPushButton(QString::fromUtf8(b.text), this);
    button->setObjectName(b.name);
    button->setAutoRepeat(false);
    button->setFocusPolicy(Qt::NoFocus);  // the keys go to the panel
    button->setToolTip(tr("key: %1").arg(QLatin1String(b.key)));
    button->setMinimumWidth(44);  // shrinks below the style's 80 px so the dock fits 1280 px
    button->setSizePolicy(QSizePolicy::Preferred, QSizePolicy::Fixed);
    const Axis axis = b.axis;
    const int sign = b.sign;
    connect(button, &QPushButton::pressed, this, [this, axis, sign] {
      setFocus(Qt::OtherFocusReason);
      press(axis, sign);
    });
    connect(button, &QPushButton::released, this, &JogPanel::release);
    grid->addWidget(button, b.row, b.col);
  }
  auto* stop = new QPushButton(tr("Stop (Space)"), this);
  stop->setObjectName("jogStop");
  stop->setFocusPolicy(Qt::NoFocus);
  stop->setMinimumWidth(44);
  connect(stop, &QPushButton::clicked, this, &JogPanel::stopRequested);
  grid->addWidget(stop, 1, 1);
  grid->addWidget(new QLabel(tr("step"), this), 3, 0);
  grid->addWidget(step_, 3, 1, 1, 3);
  grid->addWidget(new QLabel(tr("speed"), this), 4, 0);
  grid->addWidget(speed_, 4, 1, 1, 2);
  grid->addWidget(thetaSpeed_, 4, 3);

  goX_ = spin(this, "goToX", -1e6, 1e6, 2, tr(" µm"));
  goY_ = spin(this, "goToY", -1e6, 1e6, 2, tr(" µm"));
  goTheta_ = spin(this, "goToTheta", -1000, 1000, 3, tr(" mrad"));
  auto* go = new QPushButton(tr("Go to"), this);
  go->setObjectName("jogGoTo");
  go->setToolTip(tr("move to this absolute position (stage frame, from the run's start), ramped at the jog speed"));
  go->setMinimumWidth(44);
  connect(go, &QPushButton::clicked, this, [this] { emit goToRequested(goToTarget()); });
  grid->addWidget(new QLabel(tr("go to"), this), 5, 0);
  grid->addWidget(goX_, 5, 1);
  grid->addWidget(goY_, 5, 2);
  grid->addWidget(goTheta_, 5, 3);
  grid->addWidget(go, 6, 3);
  status_ = new QLabel(this);
  status_->setObjectName("jogStatus");
  status_->setWordWrap(true);
  grid->addWidget(status_, 7, 0, 1, 4);
  grid->setRowStretch(8, 1);
}

QString JogPanel::keyHelp() {
  return tr(
      "Jog keys (click the Jog panel first): ← → X−/X+, ↓ ↑ Y−/Y+, Page Down / Page Up θ−/θ+ — hold to move "
      "(continuous) or press once per step; Space stops every axis.");
}

double JogPanel::stepUm() const { return step_->currentData().toDouble(); }

void JogPanel::setStepUm(double um) {
  const int i = step_->findData(um);
  if (i >= 0) step_->setCurrentIndex(i);
}

double JogPanel::speedUmS() const { return speed_->value(); }
double JogPanel::thetaSpeedMradS() const { return thetaSpeed_->value(); }

void JogPanel::setSpeeds(double umS, double mradS) {
  speed_->setValue(umS);
  thetaSpeed_->setValue(mradS);
}

Pose2 JogPanel::goToTarget() const { return Pose2{goX_->value(), goY_->value(), goTheta_->value() * 1e-3}; }

void JogPanel::setGoToTarget(const Pose2& t) {
  goX_->setValue(t.x);
  goY_->setValue(t.y);
  goTheta_->setValue(t.theta * 1e3);
}

void JogPanel::setStatus(const QString& text) { status_->setText(text); }

void JogPanel::press(Axis axis, int sign) {
  if (!isEnabled()) return;
  const double step = stepUm();
  if (step > 0) {
    emit stepRequested(axis, sign * (axis == Axis::Theta ? step * 1e-4 : step));
    return;
  }
  if (held_ && heldAxis_ != axis) release();
  held_ = true;
  heldAxis_ = axis;
  emit holdPressed(axis, sign);
}

void JogPanel::release() {
  releaseDelay_->stop();
  heldKey_ = 0;
  if (!held_) return;
  held_ = false;
  emit holdReleased(heldAxis_);
}

void JogPanel::keyPressEvent(QKeyEvent* e) {
  struct Key {
    int key;
    Axis axis;
    int sign;
  };
  static constexpr Key kKeys[] = {{Qt::Key_Left, Axis::X, -1},         {Qt::Key_Right, Axis::X, +1},
                                  {Qt::Key_Down, Axis::Y, -1},         {Qt::Key_Up, Axis::Y, +1},
                                  {Qt::Key_PageDown, Axis::Theta, -1}, {Qt::Key_PageUp, Axis::Theta, +1}};
  if (e->key() == Qt::Key_Space) {
    if (!e->isAutoRepeat()) emit stopRequested();
    e->accept();
    return;
  }
  for (const Key& k : kKeys) {
    if (e->key() != k.key) continue;
    if (releaseDelay_->isActive() && heldKey_ == k.key) {
      releaseDelay_->stop();  // an auto-repeat the platform did not flag: the hold goes on
    } else if (!e->isAutoRepeat()) {
      press(k.axis, k.sign);
      if (held_) heldKey_ = k.key;
    }
    e->accept();
    return;
  }
  QWidget::keyPressEvent(e);
}

void JogPanel::keyReleaseEvent(QKeyEvent* e) {
  const int k = e->key();
  const bool jogKey = k == Qt::Key_Left || k == Qt::Key_Right || k == Qt::Key_Up || k == Qt::Key_Down ||
                      k == Qt::Key_PageUp || k == Qt::Key_PageDown;
  if (jogKey) {
    if (!e->isAutoRepeat() && held_ && k == heldKey_) releaseDelay_->start();
    e->accept();
    return;
  }
  QWidget::keyReleaseEvent(e);
}

void JogPanel::changeEvent(QEvent* e) {
  if (e->type() == QEvent::EnabledChange && !isEnabled()) release();
  QWidget::changeEvent(e);
}

}  // namespace mtp
