#pragma once
// The profile's optional "hardware" section: which real devices replace the built-in simulation.
//   "hardware": {"camera": "0" | 0 | "rtsp://…" | "/path/video.avi" | "/path/frames/",
//                "camera_exposure_s": 0.002}
// Absent section, absent or null "camera" = the synthetic camera. The stage always stays simulated
// (no stage driver yet). Only the syntax is checked here (hw/CameraSource.h opens it at run start).

#include <nlohmann/json.hpp>
#include <string>

namespace mtp {

/// Real devices named by a profile.
struct HardwareConfig {
  std::string camera;          ///< camera source ("" = synthetic camera)
  double cameraExposureS = 0;  ///< exposure time of that camera, s (for the mid-exposure stamp)
  bool hasCamera() const { return !camera.empty(); }
  bool operator==(const HardwareConfig&) const = default;
};

/// Reads `doc["hardware"]`; throws ConfigError naming "hardware.camera" / "hardware.camera_exposure_s"
/// on a wrong type or an impossible value (empty string, negative or fractional index, …).
HardwareConfig hardwareConfig(const nlohmann::json& doc);

}  // namespace mtp
