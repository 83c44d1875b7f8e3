#pragma once
// Camera dock: the live frame with the estimator overlay, pixel readout, histogram, saturation
// warning and contrast (eq. 4.8). GUI thread. It shows the frame the run's vision thread estimated
// (RunSession::latestFrame(), published at a throttled rate without waiting on the GUI; the GUI
// polls it when it drains), and recomputes the statistics at most kStatsHz times per second.

#include <QElapsedTimer>
#include <QWidget>
#include <cstdint>

#include "mtp/widgets/CameraOverlay.h"
#include "mtp/widgets/FrameHistogram.h"

class QLabel;
class QCheckBox;

namespace mtp {

struct LiveFrame;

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
  /// Shows a frame of the run's vision role: the image (copied), the estimator's points, lines,
  /// intersection, dots and pose, or its error as the note.
  void showLiveFrame(const LiveFrame& frame);
  /// The display overlay of `frame` (lines clipped to the frame).
  static CameraOverlay overlayOf(const LiveFrame& frame);
  /// A message instead of a frame (e.g. "camera 0 not found"); the view keeps the last frame.
  void showMessage(const QString& message);
  /// Sequence number (LiveFrame::sequence) of the last live frame shown (0 = none).
  std::uint64_t lastSequence() const { return lastSequence_; }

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
  std::uint64_t lastSequence_ = 0;
};

}  // namespace mtp
