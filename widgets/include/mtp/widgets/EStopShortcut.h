#pragma once
// The e-stop key, application-wide: F1 (the LinuxCNC convention; Esc keeps its usual job of closing
// popups and cancelling dialogs). An event filter on the QCoreApplication, so the key engages the
// latch from every window — the main window, the calibration wizards, the fullscreen target window,
// modal dialogs and message boxes, open menus and drop-downs — where a QShortcut would be shadowed
// by a modal dialog. The key is consumed (no widget sees it). GUI thread.

#include <QObject>
#include <QString>

namespace mtp {

class EStopState;

/// Engages `state` when F1 is pressed in any window of the application (see the file comment).
class EStopShortcut : public QObject {
  Q_OBJECT
 public:
  static constexpr int kKey = 0x01000030;  ///< Qt::Key_F1
  /// "F1", as shown on the buttons and in the menus.
  static QString keyText();

  /// Installs itself on the QCoreApplication; `state` must outlive it (it is usually its parent).
  explicit EStopShortcut(EStopState* state, QObject* parent = nullptr);
  ~EStopShortcut() override;

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  EStopState* state_;
};

}  // namespace mtp
