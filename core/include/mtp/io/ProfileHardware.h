#pragma once
// The profile's optional "hardware" section: which real devices replace the built-in simulation.
//   "hardware": {"camera": "0" | 0 | "rtsp://…" | "/path/video.avi" | "/path/frames/" | "aravis:ID[?…]",
//                "camera_options": {"pixel_format": "Mono12",
//                                   "roi": {"x": 0, "y": 0, "width": 1280, "height": 960},
//                                   "exposure_us": 2000, "gain": 6.0, "frame_rate_hz": 60,
//                                   "trigger": "free" | "software" | "Line0" …},
//                "camera_exposure_s": 0.002,
//                "stage": "serial:/dev/ttyACM0" | "udp:HOST:PORT"}
// Absent section, absent or null "camera" = the synthetic camera; absent or null "stage" = the
// simulated stage. Only the syntax is checked here: hw/CameraSource.h opens the camera at run start;
// the stage is opened by `mtp simulate` / `mtp calibrate` (runtime/StageLinkBench::stageSpec: a
// --stage override, else this) and by the workbench (Hardware → Stage…, which also writes it).
//
// camera_options are the GenICam features the Camera dialog sets on an "aravis:" camera (each key
// optional: absent = the camera's own value; gain in the camera's unit, dB for an SFNC Gain).
// In memory they are part of the camera's source string, as its settings query (hw/GenicamSource.h):
// reading puts them first in the query (pixel_format, roi, exposure_us, gain, fps, trigger, then
// what the string had), writing takes them out of the query again. Keys of camera_options this
// version does not know are kept as written.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace mtp {

/// Real devices named by a profile.
struct HardwareConfig {
  std::string camera;          ///< camera source with camera_options in its query ("" = synthetic camera)
  double cameraExposureS = 0;  ///< exposure time of that camera, s (for the mid-exposure stamp)
  std::string stage;           ///< stage drive: "serial:/ABSOLUTE/PATH" or "udp:HOST:PORT" ("" = simulated)
  bool hasCamera() const { return !camera.empty(); }
  bool hasStage() const { return !stage.empty(); }
  bool operator==(const HardwareConfig&) const = default;
};

/// Reads `doc["hardware"]`; throws ConfigError naming "hardware.camera" / "hardware.camera_exposure_s"
/// / "hardware.stage" / "hardware.camera_options.KEY" on a wrong type or an impossible value (empty
/// string, negative or fractional index, a stage source that is neither serial:PATH nor
/// udp:HOST:PORT, an exposure outside (0, 10⁷] µs, options for a camera that is not aravis:, …).
HardwareConfig hardwareConfig(const nlohmann::json& doc);

/// How a camera source string is written in the profile: "camera" (the source without the
/// features of camera_options; null for "") and "options" (those features under their
/// camera_options keys; null when there are none). A feature whose value does not read as its
/// type stays in the string (the run's open refuses it, naming it).
struct CameraEntry {
  nlohmann::json camera;
  nlohmann::json options;
};
CameraEntry cameraEntry(const std::string& source);

/// The keys of camera_options this version reads and writes, in their query order.
const std::vector<std::string>& cameraOptionKeys();

}  // namespace mtp
