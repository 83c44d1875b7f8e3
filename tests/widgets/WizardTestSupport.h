#pragma once
// Test helpers for the calibration wizards (offscreen QtTest).

#include <QAbstractButton>
#include <QApplication>

#include "mtp/widgets/CalibrationWizard.h"

namespace mtp::testing_support {

/// Lets the wizard's worker finish and the GUI thread process what it posted.
inline void settle(CalibrationWizard& w) {
  for (int i = 0; i < 3; ++i) {
    QApplication::processEvents();
    w.waitIdle();
  }
  QApplication::processEvents();
}

/// True when the wizard's Next button can be pressed.
inline bool nextEnabled(CalibrationWizard& w) {
  QAbstractButton* b = w.button(QWizard::NextButton);
  return b && b->isEnabled();
}

}  // namespace mtp::testing_support
