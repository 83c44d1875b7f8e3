#include "mtp/hw/GenicamSource.h"

#include <array>
#include <charconv>
#include <cmath>
#include <sstream>
#include <vector>

#include "mtp/hw/HwErrc.h"
#include "mtp/hw/MonoDepth.h"
#include "mtp/hw/MonoUnpack.h"

namespace mtp {
namespace {

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string part;
  std::istringstream in(s);
  while (std::getline(in, part, sep)) out.push_back(part);
  if (!s.empty() && s.back() == sep) out.emplace_back();
  return out;
}

bool toLong(const std::string& s, long long& v) {
  const auto* end = s.data() + s.size();
  auto r = std::from_chars(s.data(), end, v);
  return !s.empty() && r.ec == std::errc() && r.ptr == end;
}

bool toDouble(const std::string& s, double& v) {
  if (s.empty()) return false;
  std::istringstream in(s);
  in.imbue(std::locale::classic());
  in >> v;
  return !in.fail() && in.eof() && std::isfinite(v);
}

// The shortest text that reads back as `v` (std::to_chars), in the classic locale.
std::string number(double v) {
  std::array<char, 32> buf{};
  auto r = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  return std::string(buf.data(), r.ptr);
}

}  // namespace

std::string formatGenicamSource(const GenicamSource& g) {
  const AravisCameraSettings& s = g.settings;
  const AravisCameraSettings d;
  std::vector<std::string> kv;
  if (!s.pixelFormat.empty()) kv.push_back("pixel_format=" + s.pixelFormat);
  if (s.roiX && s.roiY && s.roiWidth && s.roiHeight)
    kv.push_back("roi=" + std::to_string(*s.roiX) + "," + std::to_string(*s.roiY) + "," + std::to_string(*s.roiWidth) +
                 "," + std::to_string(*s.roiHeight));
  if (s.exposureUs) kv.push_back("exposure_us=" + number(*s.exposureUs));
  if (s.gain) kv.push_back("gain=" + number(*s.gain));
  if (s.frameRateHz) kv.push_back("fps=" + number(*s.frameRateHz));
  if (s.trigger == TriggerMode::Software) kv.push_back("trigger=software");
  if (s.trigger == TriggerMode::Hardware) kv.push_back("trigger=" + s.triggerLine);
  if (s.packetSizeBytes) kv.push_back("packet_size=" + std::to_string(*s.packetSizeBytes));
  if (s.socketBufferBytes) kv.push_back("socket_buffer=" + std::to_string(*s.socketBufferBytes));
  if (s.packetResend != d.packetResend) kv.push_back(std::string("resend=") + (s.packetResend ? "1" : "0"));
  if (s.packetSocket != d.packetSocket) kv.push_back(std::string("packet_socket=") + (s.packetSocket ? "1" : "0"));
  if (s.timestampMarks != d.timestampMarks)
    kv.push_back(std::string("timestamp=") + (s.timestampMarks == TimestampMark::ExposureEnd ? "end" : "start"));
  if (s.readoutDelayNs != d.readoutDelayNs)
    kv.push_back("readout_us=" + number(static_cast<double>(s.readoutDelayNs) / 1000.0));
  if (s.timeoutS != d.timeoutS) kv.push_back("timeout_s=" + number(s.timeoutS));
  if (s.buffers != d.buffers) kv.push_back("buffers=" + std::to_string(s.buffers));
  if (s.fakeInterface) kv.push_back("fake=1");
  if (g.newest) kv.push_back(std::string("newest=") + (*g.newest ? "1" : "0"));
  std::string out = g.address;
  for (std::size_t i = 0; i < kv.size(); ++i) out += (i == 0 ? "?" : "&") + kv[i];
  return out;
}

Result<GenicamSource> parseGenicamSource(const std::string& text) {
  const std::string forms = " (aravis:ADDRESS[?key=value&…], see the README's Hardware camera section)";
  GenicamSource g;
  const auto q = text.find('?');
  g.address = text.substr(0, q);
  if (g.address.empty()) return Error{HwErrc::CameraSource, "aravis: source names no camera" + forms};
  if (g.address.find_first_of(" \t&=") != std::string::npos)
    return Error{HwErrc::CameraSource, "aravis camera '" + g.address + "' contains spaces, '&' or '='" + forms};
  if (q == std::string::npos) return g;
  AravisCameraSettings& s = g.settings;
  for (const std::string& kv : split(text.substr(q + 1), '&')) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos || eq == 0)
      return Error{HwErrc::CameraSource, "aravis setting '" + kv + "' is not key=value" + forms};
    const std::string key = kv.substr(0, eq), value = kv.substr(eq + 1);
    auto bad = [&](const std::string& what) {
      return Error{HwErrc::CameraSource, "aravis setting " + key + "='" + value + "': " + what};
    };
    long long i = 0;
    double d = 0;
    if (key == "pixel_format") {
      auto b = cameraMonoBits(value);
      if (!b.ok()) return bad(b.error().message);
      s.pixelFormat = value;
    } else if (key == "roi") {
      const auto parts = split(value, ',');
      long long v[4];
      if (parts.size() != 4) return bad("expected X,Y,W,H");
      for (int k = 0; k < 4; ++k)
        if (!toLong(parts[k], v[k]) || v[k] < 0 || v[k] > 100000 || (k >= 2 && v[k] == 0))
          return bad("expected X,Y,W,H in pixels (W, H > 0)");
      s.roiX = static_cast<int>(v[0]), s.roiY = static_cast<int>(v[1]);
      s.roiWidth = static_cast<int>(v[2]), s.roiHeight = static_cast<int>(v[3]);
    } else if (key == "exposure_us") {
      if (!toDouble(value, d) || d <= 0 || d > 1e7) return bad("expected microseconds in (0, 10^7]");
      s.exposureUs = d;
    } else if (key == "gain") {
      if (!toDouble(value, d)) return bad("expected a number");
      s.gain = d;
    } else if (key == "fps") {
      if (!toDouble(value, d) || d <= 0 || d > 100000) return bad("expected a frame rate in (0, 100000] Hz");
      s.frameRateHz = d;
    } else if (key == "trigger") {
      if (value == "free")
        s.trigger = TriggerMode::FreeRun;
      else if (value == "software")
        s.trigger = TriggerMode::Software;
      else if (value.size() > 4 && value.rfind("Line", 0) == 0 && toLong(value.substr(4), i) && i >= 0 && i < 64) {
        s.trigger = TriggerMode::Hardware;
        s.triggerLine = value;
      } else {
        return bad("expected free, software or a line (Line0, Line1, …)");
      }
    } else if (key == "packet_size") {
      if (!toLong(value, i) || i < 576 || i > 16384) return bad("expected bytes in [576, 16384]");
      s.packetSizeBytes = static_cast<int>(i);
    } else if (key == "socket_buffer") {
      if (!toLong(value, i) || i < 4096 || i > (1LL << 30)) return bad("expected bytes in [4096, 2^30]");
      s.socketBufferBytes = static_cast<int>(i);
    } else if (key == "resend") {
      if (value != "0" && value != "1") return bad("expected 0 or 1");
      s.packetResend = value == "1";
    } else if (key == "packet_socket") {
      if (value != "0" && value != "1") return bad("expected 0 or 1");
      s.packetSocket = value == "1";
    } else if (key == "timestamp") {
      if (value == "start")
        s.timestampMarks = TimestampMark::ExposureStart;
      else if (value == "end")
        s.timestampMarks = TimestampMark::ExposureEnd;
      else
        return bad("expected start or end (of the exposure)");
    } else if (key == "readout_us") {
      if (!toDouble(value, d) || d < 0 || d > 1e6) return bad("expected microseconds in [0, 10^6]");
      s.readoutDelayNs = static_cast<std::int64_t>(std::llround(d * 1000));
    } else if (key == "timeout_s") {
      if (!toDouble(value, d) || d <= 0 || d > 3600) return bad("expected seconds in (0, 3600]");
      s.timeoutS = d;
    } else if (key == "fake") {
      if (value != "0" && value != "1") return bad("expected 0 or 1");
      s.fakeInterface = value == "1";
    } else if (key == "newest") {
      if (value != "0" && value != "1") return bad("expected 0 or 1");
      g.newest = value == "1";
      s.newestFrame = *g.newest;
    } else if (key == "buffers") {
      if (!toLong(value, i) || i < 2 || i > 256) return bad("expected 2..256");
      s.buffers = static_cast<int>(i);
    } else {
      return Error{HwErrc::CameraSource, "unknown aravis setting '" + key + "'" + forms};
    }
  }
  return g;
}

}  // namespace mtp
