#include "mtp/io/ProfileHardware.h"

#include <algorithm>
#include <cmath>

#include "mtp/io/ConfigError.h"

namespace mtp {
namespace {

// "serial:/dev/ttyACM0" or "udp:HOST:PORT" (PORT 1-65535); anything else is refused.
void checkStageSource(const std::string& s) {
  const std::string key = "hardware.stage";
  const std::string forms = " (expected \"serial:/ABSOLUTE/DEVICE\" or \"udp:HOST:PORT\")";
  if (std::any_of(s.begin(), s.end(), [](unsigned char ch) { return ch <= 0x20 || ch == 0x7f; }))
    throw ConfigError(key, "stage source contains spaces or control characters" + forms);
  if (s.rfind("serial:", 0) == 0) {
    const std::string dev = s.substr(7);
    if (dev.size() < 2 || dev[0] != '/')
      throw ConfigError(key, "serial device '" + dev + "' is not an absolute path" + forms);
    return;
  }
  if (s.rfind("udp:", 0) == 0) {
    const std::string rest = s.substr(4);
    const auto colon = rest.rfind(':');
    if (colon == std::string::npos || colon == 0) throw ConfigError(key, "'" + s + "' names no host" + forms);
    const std::string port = rest.substr(colon + 1);
    if (port.empty() || port.size() > 5 ||
        !std::all_of(port.begin(), port.end(), [](char c) { return c >= '0' && c <= '9'; }) || std::stoi(port) < 1 ||
        std::stoi(port) > 65535)
      throw ConfigError(key, "port '" + port + "' is not in 1..65535" + forms);
    return;
  }
  throw ConfigError(key, "unknown stage source '" + s + "'" + forms);
}

}  // namespace

HardwareConfig hardwareConfig(const nlohmann::json& doc) {
  HardwareConfig h;
  if (!doc.is_object() || !doc.contains("hardware") || doc.at("hardware").is_null()) return h;
  const auto& hw = doc.at("hardware");
  if (!hw.is_object()) throw ConfigError("hardware", std::string("expected an object, found ") + hw.type_name());
  if (hw.contains("camera") && !hw.at("camera").is_null()) {
    const auto& c = hw.at("camera");
    if (c.is_number_unsigned() || c.is_number_integer()) {
      const long long i = c.get<long long>();
      if (i < 0 || i > 9999)
        throw ConfigError("hardware.camera", "device index " + c.dump() + " is out of range 0..9999");
      h.camera = std::to_string(i);
    } else if (c.is_string()) {
      h.camera = c.get<std::string>();
      if (h.camera.find_first_not_of(" \t") == std::string::npos)
        throw ConfigError("hardware.camera",
                          "empty camera source (give a device index, a URL, a video file or a "
                          "folder of frames; omit the key for the simulated camera)");
      if (std::any_of(h.camera.begin(), h.camera.end(), [](unsigned char ch) { return ch < 0x20; }))
        throw ConfigError("hardware.camera", "camera source contains control characters");
    } else {
      throw ConfigError("hardware.camera", std::string("expected a device index, a URL or a file name, found ") +
                                               c.type_name() + (c.is_number_float() ? " " + c.dump() : ""));
    }
  }
  if (hw.contains("camera_exposure_s") && !hw.at("camera_exposure_s").is_null()) {
    const auto& e = hw.at("camera_exposure_s");
    if (!e.is_number())
      throw ConfigError("hardware.camera_exposure_s", std::string("expected seconds, found ") + e.type_name());
    const double v = e.get<double>();
    if (!std::isfinite(v) || v < 0 || v > 10)
      throw ConfigError("hardware.camera_exposure_s", "exposure " + e.dump() + " s is outside [0, 10] s");
    h.cameraExposureS = v;
  }
  if (hw.contains("stage") && !hw.at("stage").is_null()) {
    const auto& st = hw.at("stage");
    if (!st.is_string())
      throw ConfigError("hardware.stage", std::string("expected a stage source string, found ") + st.type_name());
    h.stage = st.get<std::string>();
    checkStageSource(h.stage);
  }
  return h;
}

}  // namespace mtp
