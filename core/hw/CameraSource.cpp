#include "mtp/hw/CameraSource.h"

#include <algorithm>
#include <filesystem>

#include "mtp/hw/GenicamSource.h"
#include "mtp/hw/HwErrc.h"
#include "mtp/hw/ReplayCamera.h"
#include "mtp/hw/VideoCaptureCamera.h"

namespace mtp {

Result<CameraSourceKind> classifyCameraSource(const std::string& source) {
  if (source.empty() || source.find_first_not_of(" \t") == std::string::npos)
    return Error{HwErrc::CameraSource, "camera source is empty (give a device index, a URL, a video file or a folder)"};
  if (std::any_of(source.begin(), source.end(), [](unsigned char c) { return c < 0x20; }))
    return Error{HwErrc::CameraSource, "camera source contains control characters"};
  if (source.rfind("aravis:", 0) == 0) {
    auto g = parseGenicamSource(source.substr(7));
    if (!g.ok()) return Error{g.error().code, "camera '" + source + "': " + g.error().message};
    return CameraSourceKind::Aravis;
  }
  if (source.rfind("gst:", 0) == 0) {
    if (source.find_first_not_of(" \t", 4) == std::string::npos)
      return Error{HwErrc::CameraSource, "gst: source names no pipeline (e.g. gst:videotestsrc ! appsink)"};
    return CameraSourceKind::Gstreamer;
  }
  if (source.find_first_not_of("0123456789") == std::string::npos) {
    if (source.size() > 4) return Error{HwErrc::CameraSource, "camera device index '" + source + "' is implausible"};
    return CameraSourceKind::DeviceIndex;
  }
  const auto scheme = source.find("://");
  if (scheme != std::string::npos && scheme > 0) return CameraSourceKind::Url;
  std::error_code ec;
  const std::filesystem::path p(source);
  if (std::filesystem::is_directory(p, ec)) return CameraSourceKind::Folder;
  // A regular file, or a device node such as /dev/video0 (VideoCapture opens both by name).
  if (std::filesystem::exists(p, ec)) return CameraSourceKind::File;
  return Error{
      HwErrc::CameraSource,
      "camera source '" + source + "' is neither a device index, a URL (scheme://…) nor an existing file or folder"};
}

Result<std::unique_ptr<Camera>> openCamera(const std::string& source, double exposureS, double openTimeoutS) {
  auto kind = classifyCameraSource(source);
  if (!kind.ok()) return kind.error();
  if (*kind == CameraSourceKind::Aravis) {
#ifdef MTP_HAVE_ARAVIS
    auto g = parseGenicamSource(source.substr(7));
    if (!g.ok()) return Error{g.error().code, "camera '" + source + "': " + g.error().message};
    if (openTimeoutS > 0) g->settings.timeoutS = std::min(g->settings.timeoutS, openTimeoutS);
    // A closed loop wants the latest exposure (Fig 5.6), not the oldest queued one.
    g->settings.newestFrame = g->newest.value_or(true);
    auto a = AravisCamera::open(g->address, g->settings);
    if (!a.ok()) return a.error();
    return std::unique_ptr<Camera>(std::move(a).value());
#else
    return Error{HwErrc::CameraSource, "camera '" + source +
                                           "': this build has no GenICam support (configure with "
                                           "MTP_WITH_ARAVIS=ON, libaravis-dev installed)"};
#endif
  }
  if (*kind == CameraSourceKind::Gstreamer) {
    auto v = VideoCaptureCamera::openGstreamer(source.substr(4), exposureS, openTimeoutS);
    if (!v.ok()) return Error{v.error().code, v.error().message};
    return std::unique_ptr<Camera>(std::move(v).value());
  }
  if (*kind == CameraSourceKind::Folder) {
    auto r = ReplayCamera::open(source);
    if (!r.ok()) return r.error();
    return std::unique_ptr<Camera>(std::move(r).value());
  }
  // Only streams get the timeout: the back-ends that honour it (FFmpeg) serve URLs; files and
  // devices open without back-end parameters.
  auto v = VideoCaptureCamera::open(source, exposureS, *kind == CameraSourceKind::Url ? openTimeoutS : 0.0);
  if (!v.ok()) return v.error();
  return std::unique_ptr<Camera>(std::move(v).value());
}

}  // namespace mtp
