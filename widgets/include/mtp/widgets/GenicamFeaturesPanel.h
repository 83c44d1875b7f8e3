#pragma once
// The Camera dialog's GenICam features: exposure (µs), gain (the camera's unit), frame rate (Hz),
// region of interest (px), pixel format and trigger mode, each bounded by the camera's own limits
// and increments (GenicamFeatures.h) and labelled with them. Shows what a camera reported and turns
// the operator's values into the settings of an aravis: source. No camera access here (the dialog
// reads and applies on its worker thread). GUI thread.

#include <QWidget>

#include "mtp/hw/AravisCamera.h"
#include "mtp/hw/GenicamFeatures.h"

class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QSpinBox;

namespace mtp {

/// Editor of a GenICam camera's run features (see the file comment).
class GenicamFeaturesPanel : public QWidget {
  Q_OBJECT
 public:
  explicit GenicamFeaturesPanel(QWidget* parent = nullptr);

  /// Shows `features`: each editor takes the camera's range, increment and value; a feature the
  /// camera lacks is disabled and says so.
  void setFeatures(const GenicamFeatures& features);
  /// Back to "nothing read": every editor disabled.
  void clear();
  bool hasFeatures() const { return has_; }
  const GenicamFeatures& features() const { return features_; }

  /// `base` (the source's other settings) with the panel's values: the features the camera has;
  /// the frame rate only in free run (a triggered camera's rate is its trigger's).
  AravisCameraSettings settings(AravisCameraSettings base) const;

 private:
  GenicamFeatures features_;
  bool has_ = false;
  QDoubleSpinBox *exposure_, *gain_, *frameRate_;
  QSpinBox *roiX_, *roiY_, *roiWidth_, *roiHeight_;
  QComboBox *pixelFormat_, *trigger_;
  QLabel *exposureLimits_, *gainLimits_, *frameRateLimits_, *roiLimits_, *identity_;
};

}  // namespace mtp
