#include "mtp/widgets/EStopShortcut.h"

#include <QCoreApplication>
#include <QKeyEvent>

#include "mtp/widgets/EStopState.h"

namespace mtp {

static_assert(EStopShortcut::kKey == Qt::Key_F1);

QString EStopShortcut::keyText() { return QStringLiteral("F1"); }

EStopShortcut::EStopShortcut(EStopState* state, QObject* parent) : QObject(parent), state_(state) {
  if (QCoreApplication* app = QCoreApplication::instance()) app->installEventFilter(this);
}

EStopShortcut::~EStopShortcut() {
  if (QCoreApplication* app = QCoreApplication::instance()) app->removeEventFilter(this);
}

bool EStopShortcut::eventFilter(QObject* watched, QEvent* event) {
  const QEvent::Type t = event->type();
  if (t == QEvent::KeyPress || t == QEvent::ShortcutOverride) {
    const auto* key = static_cast<QKeyEvent*>(event);
    if (key->key() == kKey) {
      // ShortcutOverride comes first and is accepted so that no shortcut takes the key; the press
      // engages the latch and is consumed.
      if (t == QEvent::ShortcutOverride) {
        event->accept();
        return true;
      }
      if (state_) state_->engage(tr("%1 key").arg(keyText()));
      return true;
    }
  }
  return QObject::eventFilter(watched, event);
}

}  // namespace mtp
