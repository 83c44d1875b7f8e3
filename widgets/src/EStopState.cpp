#include "mtp/widgets/EStopState.h"

#include <QCoreApplication>
#include <QPointer>

#include "mtp/widgets/EStopShortcut.h"

namespace mtp {

EStopState::EStopState(QObject* parent) : QObject(parent) { setObjectName("eStopState"); }

EStopState* EStopState::application() {
  static QPointer<EStopState> instance;
  if (!instance) {
    QCoreApplication* app = QCoreApplication::instance();
    instance = new EStopState(app);
    new EStopShortcut(instance, instance);  // F1 in every window of the application
  }
  return instance;
}

void EStopState::engage(const QString& source) {
  if (latched_) return;
  latched_ = true;
  source_ = source;
  emit changed(true);
}

void EStopState::reset() {
  if (!latched_) return;
  latched_ = false;
  source_.clear();
  emit changed(false);
}

}  // namespace mtp
