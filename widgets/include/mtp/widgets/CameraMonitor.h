#pragma once
// What the camera sees, for the camera dock. The runtime keeps its frames inside its vision thread
// (RunSession exports only the measurements), so in simulation the monitor renders its own frame of
// the same synthetic camera (hw SimulatedCamera) at the latest true stage pose and target drawn,
// with the scene geometry of the runtime's vision role (VisionWorker: the LCD point under the
// principal point is the start target's reference + the stage displacement, eq. 6.1), and runs the
// real CrosshairEstimator on it for the overlay. It runs on its own QThread, takes only the newest
// request (older ones are dropped while it is busy) and never touches the loop's threads.

#include <QImage>
#include <QObject>
#include <QThread>
#include <atomic>
#include <memory>
#include <mutex>
#include <optional>

#include "mtp/geometry/Pose2.h"
#include "mtp/io/Setup.h"
#include "mtp/target/TargetLayout.h"
#include "mtp/widgets/CameraOverlay.h"

namespace mtp {

/// One scene to look at: true stage pose (stage axes from the start, µm / rad), target drawn, and
/// the start target (whose reference point was under the principal point at the start).
struct MonitorScene {
  Pose2 truth;
  TargetPlacement shown;
  TargetPlacement start;
  std::int64_t exposureNs = 0;
  bool operator==(const MonitorScene&) const = default;
};

/// Renders + estimates monitor frames on a worker thread; frameReady arrives on the owner's thread.
class CameraMonitor : public QObject {
  Q_OBJECT
 public:
  /// `layout`: the target layout as drawn (offset code enabled for the digital-code protocol).
  explicit CameraMonitor(const Setup& setup, const TargetLayout& layout, QObject* parent = nullptr);
  ~CameraMonitor() override;

  /// Queues `scene`, replacing any scene not yet started. Never blocks.
  void submit(const MonitorScene& scene);
  /// Frames rendered so far.
  long long rendered() const { return rendered_.load(); }

 signals:
  void frameReady(const QImage& frame, const mtp::CameraOverlay& overlay);

 private:
  void work();
  struct Engine;
  std::unique_ptr<Engine> engine_;
  QThread thread_;
  QObject* worker_ = nullptr;
  std::mutex mutex_;
  std::optional<MonitorScene> pending_;
  std::atomic<bool> scheduled_{false};
  std::atomic<long long> rendered_{0};
};

}  // namespace mtp
