#pragma once
// The fullscreen target window: shows the LCD image of the dynamic target pixel-exact on a chosen
// monitor — LCD pixel (i, j) is device pixel (i, j) of that screen, whatever its devicePixelRatio.
// Frameless, on the GUI thread (DESIGN.md "Threads"). Keys: B blanks it (all black), Esc closes it
// (hides; Show target brings it back), F1 is the application's e-stop (EStopShortcut). The mouse
// cursor is hidden over the target only while another screen is left for the operator; on the only
// screen it stays visible, so the window can be left with the mouse as with the keyboard.
// If its screen disappears it moves to the primary screen and says so (screenLost).

#include <QImage>
#include <QPointer>
#include <QScreen>
#include <QWidget>

namespace mtp {

/// Frameless fullscreen window that paints one LCD image 1:1 in device pixels.
class TargetWindow : public QWidget {
  Q_OBJECT
 public:
  explicit TargetWindow(QWidget* parent = nullptr);

  /// Moves the window to `screen` and shows it fullscreen there.
  void showOn(QScreen* screen);
  QScreen* targetScreen() const { return screen_; }

  /// The LCD image (RGB, one pixel per LCD pixel); painted from the screen's top-left corner.
  void setTargetImage(const QImage& image);
  const QImage& targetImage() const { return image_; }
  void setBlank(bool blank);
  bool isBlank() const { return blank_; }
  /// True when the cursor is hidden over the target (another screen is available to the operator).
  bool cursorHidden() const;
  /// Number of times the image was painted (for the "shown" notification and tests).
  long long paintCount() const { return paintCount_; }
  /// The device-pixel ratio the last paint used.
  qreal lastDevicePixelRatio() const { return lastDpr_; }

 signals:
  /// The chosen screen vanished; the window now sits on `fallback` (may be null: no screen left).
  void screenLost(const QString& lostName, QScreen* fallback);
  /// A new target image has been painted (the host's "target shown" moment, Fig 6.12).
  void imagePainted();

 protected:
  void paintEvent(QPaintEvent*) override;
  void keyPressEvent(QKeyEvent*) override;

 private:
  void onScreenRemoved(QScreen* screen);
  /// Blank cursor while another screen exists, the normal arrow on the only screen.
  void updateCursor();
  QPointer<QScreen> screen_;
  QImage image_;
  bool blank_ = false;
  bool newImage_ = false;
  long long paintCount_ = 0;
  qreal lastDpr_ = 1.0;
};

}  // namespace mtp
