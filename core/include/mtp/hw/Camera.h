#pragma once
// A camera as the vision role sees it: one grayscale frame per capture, stamped with its
// mid-exposure time on the monotonic clock. Implementations: the synthetic camera (renders the
// simulated stage's LCD through the camera model), replay of recorded frames, OpenCV VideoCapture.
// Not thread-safe: one vision thread owns a camera.

#include <cstdint>
#include <opencv2/core.hpp>
#include <string>

#include "mtp/base/Result.h"

namespace mtp {

/// One captured frame (8-bit grayscale) and its mid-exposure time.
struct CameraFrame {
  cv::Mat gray;
  std::int64_t exposureMidNs = 0;
  std::uint64_t index = 0;
  /// Half-width of the time the frame may have integrated light around exposureMidNs, ns: half
  /// the exposure plus the time stamp's uncertainty (a hardware camera's clock mapping); 0 for a
  /// camera exposed at an exact instant (the synthetic camera).
  std::int64_t exposureHalfWindowNs = 0;
};

/// Source of camera frames.
class Camera {
 public:
  virtual ~Camera() = default;
  /// Captures a frame. `exposureMidNs` is the requested mid-exposure time for simulated cameras
  /// (real cameras stamp their own frames and ignore it). Error "camera_*" when no frame.
  virtual Result<CameraFrame> capture(std::int64_t exposureMidNs) = 0;
  virtual std::string describe() const = 0;
};

}  // namespace mtp
