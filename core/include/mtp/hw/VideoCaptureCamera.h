#pragma once
// Camera over OpenCV VideoCapture: a device index ("0"), a URL (rtsp://, http://) or a video file.
// Frames are converted to 8-bit mono and stamped with the monotonic time at retrieval minus half
// the exposure time (the mid-exposure estimate; set exposureS to the camera's exposure).

#include <memory>
#include <string>

#include "mtp/hw/Camera.h"

namespace cv {
class VideoCapture;
}

namespace mtp {

/// A real camera or video source through OpenCV.
class VideoCaptureCamera final : public Camera {
 public:
  /// Opens `source`; error HwErrc::CameraOpen naming it when there is no such device / stream / file,
  /// HwErrc::CameraTimeout when it did not answer within `timeoutS` (> 0: passed to the back-end as its
  /// open and read timeout, honoured by FFmpeg; 0 = the back-end's own behaviour).
  static Result<std::unique_ptr<VideoCaptureCamera>> open(const std::string& source, double exposureS = 0.0,
                                                          double timeoutS = 0.0);
  /// Opens a GStreamer pipeline (ending in appsink) with OpenCV's GStreamer back-end. The start
  /// runs on a helper thread and is given `timeoutS` (> 0): error HwErrc::CameraTimeout naming the
  /// pipeline when it did not start by then (the helper lets go of it when it returns),
  /// HwErrc::CameraOpen when it failed (no such element, no device, not negotiated).
  static Result<std::unique_ptr<VideoCaptureCamera>> openGstreamer(const std::string& pipeline, double exposureS,
                                                                   double timeoutS);
  ~VideoCaptureCamera() override;
  /// Grabs the next frame (blocks up to one frame period); error HwErrc::CameraEnd at the end of a file.
  Result<CameraFrame> capture(std::int64_t exposureMidNs) override;
  std::string describe() const override { return "VideoCapture " + source_; }

 private:
  VideoCaptureCamera(std::unique_ptr<cv::VideoCapture> cap, std::string source, double exposureS);
  std::unique_ptr<cv::VideoCapture> cap_;
  std::string source_;
  double exposureS_;
  std::uint64_t index_ = 0;
};

}  // namespace mtp
