#pragma once
// The profile's optional "hardware" section: which real devices replace the built-in simulation.
//   "hardware": {"camera": "0" | 0 | "rtsp://…" | "/path/video.avi" | "/path/frames/",
//                "camera_exposure_s": 0.002,
//                "stage": "serial:/dev/ttyACM0" | "udp:HOST:PORT"}
// Absent section, absent or null "camera" = the synthetic camera; absent or null "stage" = the
// simulated stage. Only the syntax is checked here: hw/CameraSource.h opens the camera at run start;
// the stage is opened by `mtp simulate` / `mtp calibrate` (runtime/StageLinkBench::stageSpec: a
// --stage override, else this) and by the workbench (Hardware → Stage…, which also writes it).

#include <nlohmann/json.hpp>
#include <string>

namespace mtp {

/// Real devices named by a profile.
struct HardwareConfig {
  std::string camera;          ///< camera source ("" = synthetic camera)
  double cameraExposureS = 0;  ///< exposure time of that camera, s (for the mid-exposure stamp)
  std::string stage;           ///< stage drive: "serial:/ABSOLUTE/PATH" or "udp:HOST:PORT" ("" = simulated)
  bool hasCamera() const { return !camera.empty(); }
  bool hasStage() const { return !stage.empty(); }
  bool operator==(const HardwareConfig&) const = default;
};

/// Reads `doc["hardware"]`; throws ConfigError naming "hardware.camera" / "hardware.camera_exposure_s"
/// / "hardware.stage" on a wrong type or an impossible value (empty string, negative or fractional
/// index, a stage source that is neither serial:PATH nor udp:HOST:PORT, …).
HardwareConfig hardwareConfig(const nlohmann::json& doc);

}  // namespace mtp
