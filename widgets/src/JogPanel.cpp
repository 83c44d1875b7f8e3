#include "mtp/widgets/JogPanel.h"

#include <QComboBox>
#include <QEvent>
#include <QGridLayout>
#include <QLabel>
#include <QPushButton>
#include <QTimer>

namespace mtp {

JogPanel::JogPanel(QWidget* parent) : QWidget(parent) {
  setObjectName("jogPanel");
  step_ = new QComboBox(this);
  step_->setObjectName("jogStep");
  for (double um : {0.1, 1.0, 10.0, 100.0}) step_->addItem(QStringLiteral("%1 µm").arg(um), um);
  step_->setCurrentIndex(1);
  repeat_ = new QTimer(this);
  repeat_->setInterval(1000 / kRepeatHz);
  connect(repeat_, &QTimer::timeout, this, [this] {
    const double d = axis_ == Axis::Theta ? stepUm() * 1e-4 : stepUm();
    emit jogRequested(axis_, sign_ * d);
  });

  auto* grid = new QGridLayout(this);
  struct Btn {
    const char* text;
    const char* name;
    Axis axis;
    double sign;
    int row;
    int col;
  };
  const Btn buttons[] = {{"Y−", "jogYMinus", Axis::Y, -1, 0, 1},         {"X−", "jogXMinus", Axis::X, -1, 1, 0},
                         {"X+", "jogXPlus", Axis::X, +1, 1, 2},          {"Y+", "jogYPlus", Axis::Y, +1, 2, 1},
                         {"θ−", "jogThetaMinus", Axis::Theta, -1, 0, 3}, {"θ+", "jogThetaPlus", Axis::Theta, +1, 2, 3}};
  for (const Btn& b : buttons) {
    auto* button = new QPushButton(QString::fromUtf8(b.text), this);
    button->setObjectName(b.name);
    button->setAutoRepeat(false);
    button->setMinimumWidth(44);  // shrinks below the style's 80 px so the dock fits 1280 px
    button->setSizePolicy(QSizePolicy::Preferred, QSizePolicy::Fixed);
    const Axis axis = b.axis;
    const double sign = b.sign;
    connect(button, &QPushButton::pressed, this, [this, axis, sign] { startHold(axis, sign); });
    connect(button, &QPushButton::released, this, &JogPanel::stopHold);
    grid->addWidget(button, b.row, b.col);
  }
  grid->addWidget(new QLabel(tr("step"), this), 3, 0);
  grid->addWidget(step_, 3, 1, 1, 3);
  grid->setRowStretch(4, 1);
}

double JogPanel::stepUm() const { return step_->currentData().toDouble(); }

void JogPanel::setStepUm(double um) {
  const int i = step_->findData(um);
  if (i >= 0) step_->setCurrentIndex(i);
}

bool JogPanel::isHolding() const { return repeat_->isActive(); }

void JogPanel::startHold(Axis axis, double sign) {
  if (!isEnabled()) return;
  axis_ = axis;
  sign_ = sign;
  const double d = axis == Axis::Theta ? stepUm() * 1e-4 : stepUm();
  emit jogRequested(axis_, sign_ * d);  // the first step on press, then repeats while held
  repeat_->start();
}

void JogPanel::stopHold() {
  repeat_->stop();
  sign_ = 0;
}

void JogPanel::changeEvent(QEvent* e) {
  if (e->type() == QEvent::EnabledChange && !isEnabled()) stopHold();
  QWidget::changeEvent(e);
}

}  // namespace mtp
