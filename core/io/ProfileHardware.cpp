#include "mtp/io/ProfileHardware.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <sstream>

#include "mtp/io/ConfigError.h"
#include "mtp/io/JsonFields.h"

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

// camera_options key → its key in an aravis: source's query.
struct OptionKey {
  const char* json;
  const char* query;
};
constexpr std::array<OptionKey, 6> kOptionKeys{{{"pixel_format", "pixel_format"},
                                                {"roi", "roi"},
                                                {"exposure_us", "exposure_us"},
                                                {"gain", "gain"},
                                                {"frame_rate_hz", "fps"},
                                                {"trigger", "trigger"}}};

// The shortest text that reads back as `v`.
std::string number(double v) {
  std::array<char, 32> buf{};
  auto r = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  return std::string(buf.data(), r.ptr);
}

bool isTriggerLine(const std::string& t) {
  if (t.size() < 5 || t.size() > 6 || t.rfind("Line", 0) != 0) return false;
  int n = -1;
  auto r = std::from_chars(t.data() + 4, t.data() + t.size(), n);
  return r.ec == std::errc() && r.ptr == t.data() + t.size() && n >= 0 && n < 64;
}

// The query text of a validated camera_options object, in kOptionKeys' order ("" when none).
std::string optionsQuery(const JsonFields& o) {
  std::vector<std::string> kv;
  if (o.has("pixel_format"))
    kv.push_back("pixel_format=" + o.choice("pixel_format", {"Mono8", "Mono10", "Mono12", "Mono16"}));
  if (o.has("roi")) {
    const JsonFields r = o.object("roi");
    const int x = r.integerIn("x", 0, 100000), y = r.integerIn("y", 0, 100000);
    const int w = r.integerIn("width", 1, 100000), h = r.integerIn("height", 1, 100000);
    kv.push_back("roi=" + std::to_string(x) + "," + std::to_string(y) + "," + std::to_string(w) + "," +
                 std::to_string(h));
  }
  if (o.has("exposure_us")) kv.push_back("exposure_us=" + number(o.positiveUpTo("exposure_us", 1e7)));
  if (o.has("gain")) kv.push_back("gain=" + number(o.number("gain")));
  if (o.has("frame_rate_hz")) kv.push_back("fps=" + number(o.positiveUpTo("frame_rate_hz", 1e5)));
  if (o.has("trigger")) {
    const std::string t = o.string("trigger");
    if (t != "free" && t != "software" && !isTriggerLine(t))
      throw ConfigError(o.keyPath("trigger"), "trigger '" + t + "' is not free, software or a line (Line0 … Line63)");
    if (t != "free") kv.push_back("trigger=" + t);
  }
  std::string q;
  for (const auto& p : kv) q += (q.empty() ? "" : "&") + p;
  return q;
}

bool hasKnownOption(const nlohmann::json& o) {
  return std::any_of(kOptionKeys.begin(), kOptionKeys.end(),
                     [&](const OptionKey& k) { return o.contains(k.json) && !o.at(k.json).is_null(); });
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string part;
  std::istringstream in(s);
  while (std::getline(in, part, sep)) out.push_back(part);
  return out;
}

// The JSON value of one query setting, or null when the text does not read as its type.
nlohmann::json optionValue(const std::string& key, const std::string& value) {
  auto toDouble = [](const std::string& t, double& v) {
    auto r = std::from_chars(t.data(), t.data() + t.size(), v);
    return !t.empty() && r.ec == std::errc() && r.ptr == t.data() + t.size() && std::isfinite(v);
  };
  double d = 0;
  if (key == "pixel_format" || key == "trigger") return value.empty() ? nlohmann::json() : nlohmann::json(value);
  if (key == "roi") {
    const auto parts = split(value, ',');
    if (parts.size() != 4) return {};
    std::array<long long, 4> v{};
    for (std::size_t k = 0; k < 4; ++k) {
      auto r = std::from_chars(parts[k].data(), parts[k].data() + parts[k].size(), v[k]);
      if (parts[k].empty() || r.ec != std::errc() || r.ptr != parts[k].data() + parts[k].size()) return {};
    }
    return {{"x", v[0]}, {"y", v[1]}, {"width", v[2]}, {"height", v[3]}};
  }
  return toDouble(value, d) ? nlohmann::json(d) : nlohmann::json();
}

}  // namespace

const std::vector<std::string>& cameraOptionKeys() {
  static const std::vector<std::string> keys = [] {
    std::vector<std::string> k;
    for (const auto& o : kOptionKeys) k.emplace_back(o.json);
    return k;
  }();
  return keys;
}

CameraEntry cameraEntry(const std::string& source) {
  CameraEntry e;
  if (source.empty()) return e;
  const auto q = source.find('?');
  if (source.rfind("aravis:", 0) != 0 || q == std::string::npos) {
    e.camera = source;
    return e;
  }
  nlohmann::json options = nlohmann::json::object();
  std::string rest;
  for (const std::string& kv : split(source.substr(q + 1), '&')) {
    const auto eq = kv.find('=');
    const std::string key = kv.substr(0, eq);
    const auto known =
        std::find_if(kOptionKeys.begin(), kOptionKeys.end(), [&](const OptionKey& k) { return key == k.query; });
    nlohmann::json v;
    if (eq != std::string::npos && known != kOptionKeys.end()) v = optionValue(key, kv.substr(eq + 1));
    if (v.is_null())
      rest += (rest.empty() ? "" : "&") + kv;
    else
      options[known->json] = v;
  }
  e.camera = source.substr(0, q) + (rest.empty() ? "" : "?" + rest);
  if (!options.empty()) e.options = options;
  return e;
}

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
  if (hw.contains("camera_options") && !hw.at("camera_options").is_null()) {
    const JsonFields o(hw.at("camera_options"), "hardware.camera_options");
    if (hasKnownOption(o.json())) {
      if (h.camera.rfind("aravis:", 0) != 0)
        throw ConfigError(
            "hardware.camera_options",
            "GenICam features apply to an aravis: camera only, not to hardware.camera '" + h.camera + "'");
      const std::string q = optionsQuery(o);
      if (!q.empty()) {
        const auto at = h.camera.find('?');
        h.camera = at == std::string::npos ? h.camera + "?" + q
                                           : h.camera.substr(0, at + 1) + q +
                                                 (at + 1 < h.camera.size() ? "&" + h.camera.substr(at + 1) : "");
      }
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
