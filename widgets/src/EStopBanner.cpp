#include "mtp/widgets/EStopBanner.h"

#include <QBoxLayout>
#include <QLabel>
#include <QPushButton>

#include "mtp/widgets/EStopShortcut.h"
#include "mtp/widgets/EStopState.h"

namespace mtp {

EStopBanner::EStopBanner(EStopState* state, const QString& where, Qt::Orientation orientation, QWidget* parent)
    : QWidget(parent), state_(state) {
  setObjectName("eStopBanner");
  status_ = new QLabel(this);
  status_->setObjectName("eStopBannerStatus");
  status_->setWordWrap(true);
  status_->setStyleSheet("QLabel { background: #c00000; color: white; font-weight: bold; padding: 4px; }");
  eStop_ = new QPushButton(tr("E-STOP (%1)").arg(EStopShortcut::keyText()), this);
  eStop_->setObjectName("eStopBannerButton");
  eStop_->setMinimumHeight(40);
  eStop_->setAutoDefault(false);  // Enter in a dialog must never engage it
  eStop_->setFocusPolicy(Qt::NoFocus);
  eStop_->setStyleSheet("QPushButton { background: #c00000; color: white; font-weight: bold; font-size: 12pt; }");
  eStop_->setToolTip(tr("drive to zero now, in every window; latched until reset"));
  reset_ = new QPushButton(tr("Reset e-stop"), this);
  reset_->setObjectName("eStopBannerReset");
  reset_->setAutoDefault(false);
  auto* layout = orientation == Qt::Horizontal ? static_cast<QBoxLayout*>(new QHBoxLayout(this))
                                               : static_cast<QBoxLayout*>(new QVBoxLayout(this));
  layout->setContentsMargins(0, 0, 0, 0);
  layout->addWidget(status_, 1);
  layout->addWidget(eStop_);
  layout->addWidget(reset_);
  connect(eStop_, &QPushButton::clicked, this, [this, where] {
    if (state_) state_->engage(where);
  });
  connect(reset_, &QPushButton::clicked, this, [this] {
    if (state_) state_->reset();
  });
  if (state_) connect(state_, &EStopState::changed, this, &EStopBanner::showState);
  showState(state_ && state_->latched());
}

QString EStopBanner::statusText() const { return status_->isHidden() ? QString() : status_->text(); }

void EStopBanner::showState(bool latched) {
  status_->setText(latched ? tr("E-STOP LATCHED — drive 0; nothing moves until it is reset") : QString());
  status_->setVisible(latched);
  reset_->setEnabled(latched);
}

}  // namespace mtp
