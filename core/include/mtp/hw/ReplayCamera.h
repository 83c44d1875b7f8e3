#pragma once
// Replays recorded frames (a folder of PNG/TIFF images, sorted by name) as a camera. Frames are
// stamped with the requested exposure time, so a replay runs on the virtual clock like the
// synthetic camera. After the last frame: error HwErrc::CameraEnd (or wrap around with loop = true).

#include <filesystem>
#include <memory>
#include <vector>

#include "mtp/hw/Camera.h"

namespace mtp {

/// Camera reading recorded frames from a folder.
class ReplayCamera final : public Camera {
 public:
  /// Lists the images in `folder`; error HwErrc::CameraOpen when it is missing or holds no images.
  static Result<std::unique_ptr<ReplayCamera>> open(const std::filesystem::path& folder, bool loop = false);
  Result<CameraFrame> capture(std::int64_t exposureMidNs) override;
  std::string describe() const override { return "replay " + folder_.string(); }
  std::size_t frameCount() const { return files_.size(); }

 private:
  ReplayCamera(std::filesystem::path folder, std::vector<std::filesystem::path> files, bool loop);
  std::filesystem::path folder_;
  std::vector<std::filesystem::path> files_;
  bool loop_;
  std::size_t next_ = 0;
};

}  // namespace mtp
