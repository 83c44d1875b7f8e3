#pragma once
// The runtime's TargetSink (core/hw/TargetSink.h) for the GUI: the host role (RunSession's control
// thread) hands every newly shown target to show(), which only stores it and, when none is pending,
// posts one queued call to this sink's raster thread (never waits on it or on the GUI). That thread
// rasterizes the newest state to the LCD image (≈ 5 ms for 1280 × 1024, kept off the GUI thread) and
// hands it to the GUI thread as targetImageReady; the main window puts it on the target window and
// the preview. Intermediate states are coalesced (newest wins); order is kept.
// show() returns the call time: the GUI cannot know the frame the compositor will put it on.
// Lifetime: must outlive every session it is given to (RunController ends its session first).

#include <QImage>
#include <QObject>
#include <QThread>
#include <atomic>
#include <mutex>

#include "mtp/hw/TargetSink.h"
#include "mtp/target/LcdGeometry.h"
#include "mtp/target/TargetLayout.h"

namespace mtp {

/// Queues shown targets from the control thread, rasterizes the newest one on its own thread and
/// delivers the image on the GUI thread.
class TargetWindowSink : public QObject, public TargetSink {
  Q_OBJECT
 public:
  explicit TargetWindowSink(QObject* parent = nullptr);
  ~TargetWindowSink() override;

  /// GUI thread: the LCD and the layout as drawn (offset code on for the digital-code protocol).
  void setDisplay(const LcdGeometry& lcd, const TargetLayout& layout);

  /// Control thread: stores `state` (newest wins) and schedules its rasterization. Non-blocking
  /// apart from a short critical section and one event post.
  std::int64_t show(const TargetState& state) override;

  /// Targets received from the host / delivered on the GUI thread (delivered ≤ received: coalesced).
  long long received() const { return received_.load(); }
  long long delivered() const { return delivered_; }

  /// The LCD image of `placement` as a QImage (RGB888) sharing the raster's memory (no copy).
  static Result<QImage> rasterize(const LcdGeometry& lcd, const TargetLayout& layout, const TargetPlacement& placement);

 signals:
  /// GUI thread: the newest target the host showed, and its LCD image.
  void targetImageReady(const mtp::TargetState& state, const QImage& image);
  /// GUI thread: the target could not be drawn.
  void targetError(const QString& message);

 private:
  void render();  // raster thread
  QThread thread_;
  QObject* worker_ = nullptr;
  std::mutex mutex_;  // guards latest_, lcd_, layout_
  TargetState latest_;
  LcdGeometry lcd_;
  TargetLayout layout_;
  std::atomic<bool> pending_{false};
  std::atomic<long long> received_{0};
  long long delivered_ = 0;
};

}  // namespace mtp
