#pragma once
// Camera dock: the live frame with the estimator overlay, pixel readout, histogram, saturation
// warning and contrast (eq. 4.8). GUI thread. It only ever receives the latest frame the GUI drained
// (the vision thread hands frames over without waiting on the GUI), and recomputes the statistics
// at most kStatsHz times per second.

#include <QElapsedTimer>
#include <QWidget>

#include "mtp/widgets/CameraOverlay.h"
#include "mtp/widgets/FrameHistogram.h"

class QLabel;
class QCheckBox;

namespace mtp {

class ImageView;
class HistogramWidget;

/// Live camera view: frame, overlay, readout, histogram, contrast.
class CameraPanel : public QWidget {
  Q_OBJECT
 public:
  static constexpr double kStatsHz = 10.0;

  explicit CameraPanel(QWidget* parent = nullptr);
  /// Shows the newest frame and its overlay; `frameIndex` counts frames shown (for the readout).
  void showFrame(const QImage& frame, const CameraOverlay& overlay);
  /// A message instead of a frame (e.g. "camera 0 not found"); the view keeps the last frame.
  void showMessage(const QString& message);

  ImageView* view() const { return view_; }
  const FrameHistogram& statistics() const { return stats_; }
  long long framesShown() const { return framesShown_; }

 private:
  ImageView* view_;
  HistogramWidget* histogram_;
  QLabel* readout_;
  QLabel* contrast_;
  QLabel* warning_;
  QCheckBox* overlayBox_;
  FrameHistogram stats_;
  QElapsedTimer statsClock_;
  long long framesShown_ = 0;
};

}  // namespace mtp
