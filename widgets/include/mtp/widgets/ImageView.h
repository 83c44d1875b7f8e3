#pragma once
// Zoomable, pannable view of one image with a pixel readout (camera frames, the target preview).
// GUI thread only. Mouse wheel zooms about the cursor, left-drag pans, double-click fits.

#include <QImage>
#include <QStringList>
#include <QWidget>

#include "mtp/widgets/CameraOverlay.h"

namespace mtp {

/// Paints an image scaled by an integer-or-fractional zoom without smoothing, plus an optional overlay.
class ImageView : public QWidget {
  Q_OBJECT
 public:
  explicit ImageView(QWidget* parent = nullptr);

  /// Shows `image` (kept by value: QImage is implicitly shared, so this is cheap).
  void setImage(const QImage& image);
  const QImage& image() const { return image_; }
  void setOverlay(const CameraOverlay& overlay);
  /// The overlay's text lines as drawn, each naming its frame: "camera frame  u … px  v … px" and
  /// "stage frame  x̄ … µm  ȳ … µm  θ … mrad" (or the note of an invalid estimate).
  static QStringList overlayText(const CameraOverlay& overlay);
  const CameraOverlay& overlay() const { return overlay_; }
  void setOverlayVisible(bool on);

  /// Zoom factor (screen px per image px) and the image point at the widget's top-left.
  double zoom() const { return zoom_; }
  void setZoom(double zoom, QPointF anchorWidget);
  void fitToWindow();
  /// Shows image point `imagePx` at the widget centre with `zoom` (stops following the window size).
  void centerOn(QPointF imagePx, double zoom);
  /// True once the user zoomed or panned by hand (owners then stop re-centring).
  bool userMoved() const { return userMoved_; }
  /// Widget position → image coordinates (px, pixel centres at integers).
  QPointF toImage(QPointF widgetPos) const;
  QPointF toWidget(QPointF imagePos) const;

  QSize sizeHint() const override { return {480, 360}; }

 signals:
  /// The cursor is over image pixel (u, v) with grey level `level` (−1 outside the image).
  void pixelHovered(int u, int v, int level);

 protected:
  void paintEvent(QPaintEvent*) override;
  void wheelEvent(QWheelEvent*) override;
  void mousePressEvent(QMouseEvent*) override;
  void mouseMoveEvent(QMouseEvent*) override;
  void mouseReleaseEvent(QMouseEvent*) override;
  void mouseDoubleClickEvent(QMouseEvent*) override;
  void resizeEvent(QResizeEvent*) override;

 private:
  void paintOverlay(class QPainter& p) const;
  QImage image_;
  CameraOverlay overlay_;
  bool overlayVisible_ = true;
  bool fitted_ = true;  ///< follow the window size until the user zooms
  double zoom_ = 1.0;
  QPointF origin_;  ///< image coordinates of the widget's (0, 0), in image px (edge, not centre)
  QPoint dragStart_;
  QPointF dragOrigin_;
  bool dragging_ = false;
  bool userMoved_ = false;
};

}  // namespace mtp
