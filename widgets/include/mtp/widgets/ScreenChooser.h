#pragma once
// Picks the monitor for the target window: a list of the screens with name, resolution (device
// pixels), refresh rate and device-pixel ratio, an "identify" flash, and show/hide of the target
// window. Follows screens being added and removed. GUI thread.

#include <QWidget>

class QComboBox;
class QPushButton;
class QScreen;

namespace mtp {

/// Screen list + identify + "show target on this screen".
class ScreenChooser : public QWidget {
  Q_OBJECT
 public:
  explicit ScreenChooser(QWidget* parent = nullptr);

  /// "name — W×H px @ R Hz (dpr D)" for one screen; resolution in device pixels.
  static QString describe(const QScreen* screen);
  QScreen* selectedScreen() const;
  void selectScreen(const QScreen* screen);
  int screenCount() const;
  /// Flashes a large label with each screen's number and description on that screen for `ms`.
  void identify(int ms = 1500);

 signals:
  void showTargetRequested(QScreen* screen);
  void hideTargetRequested();

 private:
  void refresh();
  QComboBox* combo_;
  QPushButton* identifyButton_;
  QPushButton* showButton_;
  QPushButton* hideButton_;
};

}  // namespace mtp
