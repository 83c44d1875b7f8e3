#include "mtp/hw/ReplayCamera.h"

#include <algorithm>

#include "mtp/hw/HwErrc.h"
#include "mtp/vision/FrameInput.h"

namespace mtp {

ReplayCamera::ReplayCamera(std::filesystem::path folder, std::vector<std::filesystem::path> files, bool loop)
    : folder_(std::move(folder)), files_(std::move(files)), loop_(loop) {}

Result<std::unique_ptr<ReplayCamera>> ReplayCamera::open(const std::filesystem::path& folder, bool loop) {
  std::error_code ec;
  if (!std::filesystem::is_directory(folder, ec))
    return Error{HwErrc::CameraOpen, "replay folder '" + folder.string() + "' does not exist"};
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(folder, ec)) {
    std::string ext = e.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    if (ext == ".png" || ext == ".tif" || ext == ".tiff" || ext == ".pgm" || ext == ".bmp") files.push_back(e.path());
  }
  if (files.empty()) return Error{HwErrc::CameraOpen, "replay folder '" + folder.string() + "' holds no images"};
  std::sort(files.begin(), files.end());
  return std::unique_ptr<ReplayCamera>(new ReplayCamera(folder, std::move(files), loop));
}

Result<CameraFrame> ReplayCamera::capture(std::int64_t exposureMidNs) {
  if (next_ >= files_.size()) {
    if (!loop_) return Error{HwErrc::CameraEnd, "replay of '" + folder_.string() + "' has no more frames"};
    next_ = 0;
  }
  const auto& file = files_[next_];
  auto img = readGray8(file);
  if (!img.ok()) return Error{HwErrc::CameraRead, "frame '" + file.string() + "': " + img.error().message};
  return CameraFrame{std::move(img).value(), exposureMidNs, next_++};
}

}  // namespace mtp
