#pragma once
// Opening a camera from a source string as written in a profile ("hardware": {"camera": …}) or the
// GUI's camera dialog:
//   "0", "1", …           → OpenCV device index (VideoCaptureCamera)
//   "scheme://…"          → stream URL (rtsp, http, …; VideoCaptureCamera)
//   an existing folder    → recorded frames (ReplayCamera, sorted by name)
//   an existing file      → video file or device node, e.g. /dev/video0 (VideoCaptureCamera)
//   "aravis:ADDRESS[?…]"  → GenICam camera through Aravis (AravisCamera; GenicamSource.h has the
//                           settings); error HwErrc::CameraSource in a build without Aravis
//   "gst:PIPELINE"        → a GStreamer pipeline ending in appsink, through OpenCV (CAP_GSTREAMER),
//                           e.g. "gst:v4l2src ! videoconvert ! appsink"; its start is bounded by
//                           `openTimeoutS`
// Opening a file or folder is quick; a device or a stream may take as long as it needs, a stream at
// most `openTimeoutS` (a URL to a silent server blocks OpenCV's FFmpeg back-end ≈ 30 s without it):
// call it off the GUI thread.

#include <memory>
#include <string>

#include "mtp/base/Result.h"
#include "mtp/hw/Camera.h"

namespace mtp {

/// What a source string names (syntax only; nothing is opened).
enum class CameraSourceKind { DeviceIndex, Url, Folder, File, Aravis, Gstreamer };

/// Classifies `source`; error HwErrc::CameraSource naming the problem (empty, missing file, …).
Result<CameraSourceKind> classifyCameraSource(const std::string& source);

/// Default limit on opening (and on each frame read of) a stream URL, s.
inline constexpr double kCameraOpenTimeoutS = 5.0;

/// Opens `source` (see above); error HwErrc::CameraSource / HwErrc::CameraOpen / HwErrc::CameraTimeout with a
/// message naming it. `exposureS`: the camera's exposure time, for the mid-exposure stamp of
/// VideoCapture frames. `openTimeoutS` (> 0): limit for a URL's open and frame reads.
Result<std::unique_ptr<Camera>> openCamera(const std::string& source, double exposureS = 0.0,
                                           double openTimeoutS = kCameraOpenTimeoutS);

}  // namespace mtp
