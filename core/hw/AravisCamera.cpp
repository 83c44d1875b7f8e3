#include "mtp/hw/AravisCamera.h"

#include <arpa/inet.h>
#include <arv.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <pthread.h>
#include <sched.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <mutex>
#include <optional>
#include <thread>

#include "AravisFakeFill.h"
#include "mtp/hw/FakeFrameSource.h"
#include "mtp/hw/HwErrc.h"
#include "mtp/hw/MonoDepth.h"
#include "mtp/hw/MonoUnpack.h"

namespace mtp {
namespace {

std::int64_t clockNs(clockid_t id) {
  timespec ts{};
  clock_gettime(id, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

// Takes the message out of a GError (and frees it); "" when there was none.
std::string take(GError*& error) {
  if (error == nullptr) return {};
  std::string m = error->message != nullptr ? error->message : "unknown error";
  g_clear_error(&error);
  return m;
}

bool isIpv4(const std::string& s) {
  in_addr a{};
  return ::inet_pton(AF_INET, s.c_str(), &a) == 1;
}

// The local address the kernel would send to `device` from: a connected UDP socket sends nothing.
std::string localAddressFor(const std::string& device) {
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  if (fd < 0) return "0.0.0.0";
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(3956);
  ::inet_pton(AF_INET, device.c_str(), &to.sin_addr);
  std::string out = "0.0.0.0";
  if (::connect(fd, reinterpret_cast<sockaddr*>(&to), sizeof to) == 0) {
    sockaddr_in me{};
    socklen_t len = sizeof me;
    char buf[INET_ADDRSTRLEN] = {};
    if (::getsockname(fd, reinterpret_cast<sockaddr*>(&me), &len) == 0 &&
        ::inet_ntop(AF_INET, &me.sin_addr, buf, sizeof buf) != nullptr)
      out = buf;
  }
  ::close(fd);
  return out;
}

const char* statusName(ArvBufferStatus s) {
  switch (s) {
    case ARV_BUFFER_STATUS_SUCCESS:
      return "ok";
    case ARV_BUFFER_STATUS_MISSING_PACKETS:
      return "missing_packets";
    case ARV_BUFFER_STATUS_TIMEOUT:
      return "timeout";
    case ARV_BUFFER_STATUS_SIZE_MISMATCH:
      return "size_mismatch";
    case ARV_BUFFER_STATUS_ABORTED:
      return "aborted";
    default:
      return "failed";
  }
}

// Forward distance from frame id `prev` to `id`. GigE Vision 1.x ids run 1..65535 and wrap to 1
// (0 is invalid); 64-bit ids (GigE Vision 2, USB3 Vision) do not wrap. A distance of half the id
// space or more is an older frame completing late (a timed-out buffer), reported as < 0.
std::int64_t frameIdStep(std::uint64_t prev, std::uint64_t id) {
  if (prev > 0xFFFF || id > 0xFFFF) return static_cast<std::int64_t>(id - prev);
  const std::int64_t fwd =
      ((static_cast<std::int64_t>(id) - static_cast<std::int64_t>(prev)) % 0xFFFF + 0xFFFF) % 0xFFFF;
  return fwd < 0x8000 ? fwd : fwd - 0xFFFF;
}

// Aravis keeps which interfaces it asks in global state; opening by id asks only the
// non-broadcasting ones. One open at a time.
std::mutex& interfaceMutex() {
  static std::mutex m;
  return m;
}

// Aravis' stream callback (ARV_STREAM_CALLBACK_TYPE_INIT runs once on the stream thread, before
// it receives): raises the thread to SCHED_FIFO at StreamPriority::priority.
struct StreamPriority {
  int priority = 0;
  std::atomic<bool>* granted = nullptr;
};

void onStreamEvent(void* data, ArvStreamCallbackType type, ArvBuffer* /*buffer*/) {
  if (type != ARV_STREAM_CALLBACK_TYPE_INIT) return;
  auto* p = static_cast<StreamPriority*>(data);
  if (p->priority <= 0) return;
  sched_param sp{};
  sp.sched_priority = std::min(p->priority, sched_get_priority_max(SCHED_FIFO));
  p->granted->store(pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp) == 0, std::memory_order_release);
}

}  // namespace

struct AravisCamera::Impl {
  std::string source;
  AravisCameraSettings settings;
  ArvCamera* camera = nullptr;
  ArvStream* stream = nullptr;
  bool acquiring = false;
  bool isGv = false;
  bool isFake = false;
  std::string pixelFormat;
  int bits = 8;
  int width = 0, height = 0;
  double exposureUs = 0;
  std::size_t payload = 0;
  DeviceClockMapping mapping;
  AravisStreamStats stats;
  bool haveFrameId = false;
  std::uint64_t lastFrameId = 0;
  std::array<std::uint64_t, 64> recentLost{};  // ids counted lost lately (ring), to undo on a late arrival
  std::size_t recentLostNext = 0;
  std::uint64_t underrunsAccounted = 0;  // Aravis' underrun count at the last gap put down to them

  std::uint64_t streamUnderruns() const {
    guint64 completed = 0, failures = 0, underruns = 0;
    if (stream != nullptr) arv_stream_get_statistics(stream, &completed, &failures, &underruns);
    return underruns;
  }
  std::int64_t transportDelayNs = 0;
  std::uint64_t index = 0;
  std::unique_ptr<aravis_detail::FillContext> fill;
  std::string vendor, model, serial;
  std::atomic<bool> streamRealtime{false};  // written by Aravis' stream thread at its start
  StreamPriority streamPriority;            // the stream callback's data (lives as long as the stream)

  bool silent = false;  // the last grab got nothing: the camera may be gone
  std::string lastError;

  ~Impl() {
    // Stopping a camera that no longer answers costs Aravis' GVCP retries per command (seconds):
    // then the stop and the release run on a detached thread, and the owner does not wait.
    ArvCamera* c = camera;
    ArvStream* st = stream;
    const bool stop = acquiring;
    auto teardown = [c, st, stop] {
      if (stop && c != nullptr) arv_camera_stop_acquisition(c, nullptr);
      if (st != nullptr) {
        arv_stream_set_emit_signals(st, FALSE);
        g_object_unref(st);
      }
      if (c != nullptr) g_object_unref(c);
    };
    if (silent && isGv)
      std::thread(teardown).detach();
    else
      teardown();
  }

  /// Bytes of a w × h frame in the camera's pixel format (packed: MonoUnpack.h).
  std::size_t frameBytes(int w, int h) const {
    if (isPackedMono(pixelFormat)) return packedMonoBytes(w, h, bits);
    return static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * (bits > 8 ? 2 : 1);
  }

  /// One popped buffer as a frame or dropped-frame record, counted; the buffer goes back.
  AravisFrame receive(ArvBuffer* buffer);

  Error fail(std::error_code code, const std::string& what) {
    Error e{code, "camera '" + source + "': " + what};
    lastError = e.message;
    return e;
  }

  /// check, connect and configure: the camera found and set up, no stream yet (open() and
  /// openControl() go on from here).
  static Result<std::unique_ptr<Impl>> connected(const std::string& address, const AravisCameraSettings& settings);
  // The stages of open(): find the camera (no stream yet), set the features of `s` on it.
  std::optional<Error> check(const AravisCameraSettings& s);
  std::optional<Error> connect(const std::string& address);
  std::optional<Error> configure(const AravisCameraSettings& s);
};

// Settings that are refused before any camera is asked.
std::optional<Error> AravisCamera::Impl::check(const AravisCameraSettings& s) {
  const bool roiAll = s.roiX && s.roiY && s.roiWidth && s.roiHeight;
  const bool roiAny = s.roiX || s.roiY || s.roiWidth || s.roiHeight;
  if (roiAny && !roiAll) return fail(HwErrc::CameraConfig, "a region of interest needs x, y, width and height");
  if (!s.pixelFormat.empty()) {
    auto b = cameraMonoBits(s.pixelFormat);
    if (!b.ok()) return fail(HwErrc::CameraFormat, b.error().message);
  }
  return std::nullopt;
}

AravisCamera::AravisCamera(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
AravisCamera::~AravisCamera() = default;

std::optional<Error> AravisCamera::Impl::connect(const std::string& address) {
  if (address.empty()) return fail(HwErrc::CameraSource, "no camera address, serial or id given");
  GError* err = nullptr;
  if (isIpv4(address)) {
    // GigE Vision, straight to the camera: GVCP to ADDRESS:3956, no discovery.
    const std::string local = localAddressFor(address);
    GInetAddress* iface = g_inet_address_new_from_string(local.c_str());
    GInetAddress* dev = g_inet_address_new_from_string(address.c_str());
    ArvDevice* device = arv_gv_device_new(iface, dev, &err);
    g_object_unref(iface);
    g_object_unref(dev);
    if (device == nullptr)
      return fail(HwErrc::CameraOpen,
                  "no GigE Vision camera answers at " + address + " (from " + local + "): " + take(err));
    camera = arv_camera_new_with_device(device, &err);
    g_object_unref(device);
  } else {
    std::lock_guard<std::mutex> lock(interfaceMutex());
    if (settings.fakeFrames != nullptr) {
      auto xml = aravis_detail::fakeGenicamFile();
      if (!xml.ok()) return fail(HwErrc::CameraOpen, xml.error().message);
      arv_set_fake_camera_genicam_filename(xml->c_str());
      arv_enable_interface("Fake");
    } else if (settings.fakeInterface) {
      arv_set_fake_camera_genicam_filename(nullptr);  // Aravis' own camera and test pattern
      arv_enable_interface("Fake");
    }
    // Ask only the interfaces that do not broadcast: GigE cameras are named by their address.
    std::vector<std::string> disabled;
    for (unsigned i = 0; i < arv_get_n_interfaces(); ++i) {
      const std::string id = arv_get_interface_id(i);
      if (id == "GigEVision") {
        arv_disable_interface(id.c_str());
        disabled.push_back(id);
      }
    }
    camera = arv_camera_new(address.c_str(), &err);
    for (const auto& id : disabled) arv_enable_interface(id.c_str());
    arv_disable_interface("Fake");  // Aravis' default again: the next open asks it only when told to
  }
  if (camera == nullptr) {
    const std::string why = take(err);
    return fail(HwErrc::CameraOpen, "no such camera (" + (why.empty() ? std::string("not found") : why) +
                                        "; a GigE Vision camera is opened by its IPv4 address, a USB3 Vision one by "
                                        "its serial number or Aravis id; `mtp grab --list` lists them)");
  }
  // A value outside a feature's min/max (or off its increment) is refused, not written (Aravis'
  // default writes it and leaves the camera to clamp it, or not).
  arv_camera_set_range_check_policy(camera, ARV_RANGE_CHECK_POLICY_ENABLE);
  isGv = arv_camera_is_gv_device(camera);
  ArvDevice* device = arv_camera_get_device(camera);
  isFake = ARV_IS_FAKE_DEVICE(device);
  if (settings.fakeFrames != nullptr) {
    if (!isFake) return fail(HwErrc::CameraOpen, "is not a camera of Aravis' Fake interface");
    fill = std::make_unique<aravis_detail::FillContext>();
    fill->source = settings.fakeFrames;
    aravis_detail::serveFromSource(arv_fake_device_get_fake_camera(ARV_FAKE_DEVICE(device)), fill.get(),
                                   settings.frameRateHz.value_or(60.0), settings.exposureUs.value_or(1000.0));
  }
  auto vendorName = [&](const char* s) { return std::string(s != nullptr ? s : ""); };
  vendor = vendorName(arv_camera_get_vendor_name(camera, nullptr));
  model = vendorName(arv_camera_get_model_name(camera, nullptr));
  serial = vendorName(arv_camera_get_device_serial_number(camera, nullptr));
  return std::nullopt;
}

// Configuration, in the order GenICam features depend on one another.
std::optional<Error> AravisCamera::Impl::configure(const AravisCameraSettings& s) {
  GError* err = nullptr;
  if (!s.pixelFormat.empty()) {
    arv_camera_set_pixel_format_from_string(camera, s.pixelFormat.c_str(), &err);
    if (err) return fail(HwErrc::CameraFormat, "refuses pixel format " + s.pixelFormat + ": " + take(err));
  }
  if (s.roiX && s.roiY && s.roiWidth && s.roiHeight) {
    arv_camera_set_region(camera, *s.roiX, *s.roiY, *s.roiWidth, *s.roiHeight, &err);
    if (err) return fail(HwErrc::CameraConfig, "refuses the region of interest: " + take(err));
  }
  arv_camera_set_acquisition_mode(camera, ARV_ACQUISITION_MODE_CONTINUOUS, &err);
  take(err);  // not every camera has the feature; continuous is the default
  if (s.exposureUs) {
    arv_camera_set_exposure_time(camera, *s.exposureUs, &err);
    if (err)
      return fail(HwErrc::CameraConfig, "refuses exposure " + std::to_string(*s.exposureUs) + " µs: " + take(err));
  }
  if (s.gain) {
    arv_camera_set_gain(camera, *s.gain, &err);
    if (err) return fail(HwErrc::CameraConfig, "refuses gain " + std::to_string(*s.gain) + ": " + take(err));
  }
  switch (s.trigger) {
    case TriggerMode::FreeRun:
      arv_camera_clear_triggers(camera, &err);
      take(err);
      if (s.frameRateHz) {
        arv_camera_set_frame_rate(camera, *s.frameRateHz, &err);
        if (err)
          return fail(HwErrc::CameraConfig,
                      "refuses frame rate " + std::to_string(*s.frameRateHz) + " Hz: " + take(err));
      }
      break;
    case TriggerMode::Software:
      arv_camera_set_trigger(camera, "Software", &err);
      if (err) return fail(HwErrc::CameraConfig, "has no software trigger: " + take(err));
      break;
    case TriggerMode::Hardware:
      arv_camera_set_trigger(camera, s.triggerLine.c_str(), &err);
      if (err) return fail(HwErrc::CameraConfig, "cannot trigger on " + s.triggerLine + ": " + take(err));
      break;
  }
  return std::nullopt;
}

Result<std::unique_ptr<AravisCamera::Impl>> AravisCamera::Impl::connected(const std::string& address,
                                                                          const AravisCameraSettings& settings) {
  auto impl = std::make_unique<Impl>();
  impl->source = "aravis:" + address;
  impl->settings = settings;
  if (auto e = impl->check(settings)) return *e;
  if (auto e = impl->connect(address)) return *e;
  if (auto e = impl->configure(settings)) return *e;
  return impl;
}

Result<std::unique_ptr<AravisCamera>> AravisCamera::open(const std::string& address,
                                                         const AravisCameraSettings& settings) {
  auto connected = Impl::connected(address, settings);
  if (!connected) return connected.error();
  std::unique_ptr<Impl> impl = std::move(connected).value();
  Impl& m = *impl;
  GError* err = nullptr;
  ArvDevice* device = arv_camera_get_device(m.camera);

  // What the camera now runs with.
  const char* pf = arv_camera_get_pixel_format_as_string(m.camera, &err);
  if (err || pf == nullptr) return m.fail(HwErrc::CameraFormat, "has no readable PixelFormat: " + take(err));
  m.pixelFormat = pf;
  auto bits = cameraMonoBits(m.pixelFormat);
  if (!bits.ok())
    return m.fail(HwErrc::CameraFormat, "sends " + m.pixelFormat + ", not Mono8/10/12/16 (set the pixel format)");
  m.bits = *bits;
  gint x = 0, y = 0, w = 0, h = 0;
  arv_camera_get_region(m.camera, &x, &y, &w, &h, &err);
  if (err) return m.fail(HwErrc::CameraConfig, "has no readable region: " + take(err));
  m.width = w, m.height = h;
  if (static_cast<long long>(w) * h > settings.maxPixels)
    return m.fail(HwErrc::CameraFormat, std::to_string(w) + "×" + std::to_string(h) +
                                            " frames exceed the estimators' " + std::to_string(settings.maxPixels) +
                                            " pixels (set a region of interest)");
  if (w < settings.minSidePx || h < settings.minSidePx)
    return m.fail(HwErrc::CameraFormat, std::to_string(w) + "×" + std::to_string(h) +
                                            " frames are below the estimators' " + std::to_string(settings.minSidePx) +
                                            " px per side");
  if (arv_camera_is_exposure_time_available(m.camera, nullptr)) {
    m.exposureUs = arv_camera_get_exposure_time(m.camera, &err);
    take(err);
  } else {
    m.exposureUs = settings.exposureUs.value_or(0.0);
  }
  const auto exposureNs = static_cast<std::int64_t>(std::llround(m.exposureUs * 1000.0));
  if (m.isGv) {
    // The network's share of the fixed delay: half the shortest GVCP round trip (a register
    // read), the path a GVSP leader takes one way (symmetric-path assumption, as NTP's).
    std::int64_t best = INT64_MAX;
    for (int k = 0; k < 16; ++k) {
      guint32 value = 0;
      const std::int64_t t0 = clockNs(CLOCK_MONOTONIC);
      if (!arv_device_read_register(device, 0x0000, &value, &err)) {
        take(err);
        continue;
      }
      best = std::min(best, clockNs(CLOCK_MONOTONIC) - t0);
    }
    m.transportDelayNs = best == INT64_MAX ? 0 : best / 2;
  }
  m.mapping =
      DeviceClockMapping({.fixedDelayNs = settings.readoutDelayNs + m.transportDelayNs +
                                          (settings.timestampMarks == TimestampMark::ExposureStart ? exposureNs : 0),
                          .windowNs = settings.clockWindowNs});

  if (m.isGv) {
    if (settings.packetSizeBytes) {
      arv_camera_gv_set_packet_size(m.camera, *settings.packetSizeBytes, &err);
      if (err)
        return m.fail(HwErrc::CameraConfig,
                      "refuses packet size " + std::to_string(*settings.packetSizeBytes) + ": " + take(err));
    }
  }
  if (m.isGv && !settings.packetSocket)
    arv_camera_gv_set_stream_options(m.camera, ARV_GV_STREAM_OPTION_PACKET_SOCKET_DISABLED);
  m.streamPriority = {settings.streamPriority, &m.streamRealtime};
  m.stream = arv_camera_create_stream(m.camera, &onStreamEvent, &m.streamPriority, &err);
  if (m.stream == nullptr) return m.fail(HwErrc::CameraOpen, "cannot open its stream: " + take(err));
  if (ARV_IS_GV_STREAM(m.stream)) {
    g_object_set(m.stream, "packet-resend",
                 settings.packetResend ? ARV_GV_STREAM_PACKET_RESEND_ALWAYS : ARV_GV_STREAM_PACKET_RESEND_NEVER,
                 nullptr);
  }
  m.payload = arv_camera_get_payload(m.camera, &err);
  if (err || m.payload == 0) return m.fail(HwErrc::CameraOpen, "reports no payload size: " + take(err));
  const std::size_t needed = m.frameBytes(w, h);
  if (ARV_IS_GV_STREAM(m.stream)) {
    // A frame comes in a burst (at once over loopback, at wire speed on a link); the kernel books
    // each datagram at about twice its size. Unset: eight frames, within [1, 64] MiB (the kernel
    // caps it at net.core.rmem_max).
    const long long fallback = std::clamp<long long>(8LL * static_cast<long long>(m.payload), 1LL << 20, 1LL << 26);
    g_object_set(m.stream, "socket-buffer", ARV_GV_STREAM_SOCKET_BUFFER_FIXED, "socket-buffer-size",
                 static_cast<gint>(settings.socketBufferBytes.value_or(static_cast<int>(fallback))), nullptr);
  }
  if (m.payload < needed)
    return m.fail(HwErrc::CameraFormat, "payload " + std::to_string(m.payload) + " bytes is less than a " +
                                            std::to_string(w) + "×" + std::to_string(h) + " " + m.pixelFormat +
                                            " frame");
  for (int i = 0; i < std::max(2, settings.buffers); ++i)
    arv_stream_push_buffer(m.stream, arv_buffer_new_allocate(m.payload));
  arv_camera_start_acquisition(m.camera, &err);
  if (err) return m.fail(HwErrc::CameraOpen, "does not start its acquisition: " + take(err));
  m.acquiring = true;
  return std::unique_ptr<AravisCamera>(new AravisCamera(std::move(impl)));
}

Result<std::unique_ptr<AravisCamera>> AravisCamera::openControl(const std::string& address,
                                                                const AravisCameraSettings& settings) {
  auto connected = Impl::connected(address, settings);
  if (!connected) return connected.error();
  std::unique_ptr<Impl> impl = std::move(connected).value();
  Impl& m = *impl;
  GError* err = nullptr;
  const char* pf = arv_camera_get_pixel_format_as_string(m.camera, &err);
  m.pixelFormat = pf != nullptr ? pf : "";
  take(err);
  gint x = 0, y = 0;
  arv_camera_get_region(m.camera, &x, &y, &m.width, &m.height, &err);
  take(err);
  return std::unique_ptr<AravisCamera>(new AravisCamera(std::move(impl)));
}

Result<AravisFrame> AravisCamera::grab() {
  Impl& m = *impl_;
  if (m.stream == nullptr) return m.fail(HwErrc::CameraConfig, "is open for its features only (no stream)");
  GError* err = nullptr;
  if (m.settings.trigger == TriggerMode::Software) {
    arv_camera_software_trigger(m.camera, &err);
    if (err) return m.fail(HwErrc::CameraTrigger, "refuses the software trigger: " + take(err));
  }
  const auto timeoutUs = static_cast<guint64>(std::max(0.001, m.settings.timeoutS) * 1e6);
  ArvBuffer* buffer = arv_stream_timeout_pop_buffer(m.stream, timeoutUs);
  m.silent = buffer == nullptr;
  if (buffer == nullptr) {
    ++m.stats.timeouts;
    char limit[32];
    std::snprintf(limit, sizeof limit, "%.1f", m.settings.timeoutS);
    return m.fail(HwErrc::CameraTimeout, std::string("sent no frame within ") + limit + " s");
  }
  return m.receive(buffer);
}

AravisFrame AravisCamera::Impl::receive(ArvBuffer* buffer) {
  Impl& m = *this;
  const std::int64_t realNow = clockNs(CLOCK_REALTIME), monoNow = clockNs(CLOCK_MONOTONIC);
  AravisFrame f;
  const ArvBufferStatus status = arv_buffer_get_status(buffer);
  f.status = statusName(status);
  f.frameId = arv_buffer_get_frame_id(buffer);
  f.deviceTimestampNs = static_cast<std::int64_t>(arv_buffer_get_timestamp(buffer));
  const auto system = static_cast<std::int64_t>(arv_buffer_get_system_timestamp(buffer));
  f.hostArrivalNs = system > 0 ? system - (realNow - monoNow) : monoNow;
  if (f.frameId != 0) {  // 0: no id (invalid in GigE Vision)
    const std::int64_t step = m.haveFrameId ? frameIdStep(m.lastFrameId, f.frameId) : 1;
    if (step > 1) {
      // A gap while Aravis counted underruns (packets that found no free buffer) since the last
      // gap: those frames were dropped on the host, for want of a consumer, not lost in
      // transport; they never arrive late.
      const std::uint64_t underruns = m.streamUnderruns();
      f.lostBefore = static_cast<std::uint64_t>(step - 1);
      if (underruns > m.underrunsAccounted) {
        m.underrunsAccounted = underruns;
        m.stats.unbuffered += f.lostBefore;
      } else {
        for (std::uint64_t k = 1; k <= f.lostBefore && k <= m.recentLost.size(); ++k)
          m.recentLost[m.recentLostNext++ % m.recentLost.size()] = f.frameId - k;
        m.stats.lost += f.lostBefore;
      }
    } else if (step < 0) {
      // An older frame completing late: it was counted lost when its successor came.
      for (auto& id : m.recentLost)
        if (id == f.frameId) {
          id = 0;
          --m.stats.lost;
          f.late = true;
          break;
        }
    }
    if (step > 0 || !m.haveFrameId) m.lastFrameId = f.frameId;
    m.haveFrameId = true;
  }
  if (status == ARV_BUFFER_STATUS_SUCCESS) {
    const int w = arv_buffer_get_image_width(buffer), h = arv_buffer_get_image_height(buffer);
    const auto format = static_cast<std::uint32_t>(arv_buffer_get_image_pixel_format(buffer));
    std::size_t size = 0;
    const void* data = arv_buffer_get_image_data(buffer, &size);
    const std::size_t needed = m.frameBytes(w, h);
    // Aravis' in-process Fake stream does not report the size a fill callback wrote (0); its
    // buffer is ours, m.payload bytes, and Aravis checked it holds the frame before filling it.
    if (m.isFake && size == 0 && needed <= m.payload) size = needed;
    if (format != monoPfncCode(m.pixelFormat))
      f.status = "format_changed";
    else if (w != m.width || h != m.height || size < needed || data == nullptr)
      f.status = "size_mismatch";
    else if (isPackedMono(m.pixelFormat)) {
      auto unpacked = unpackMono(static_cast<const std::uint8_t*>(data), size, w, h, m.bits);
      if (unpacked.ok()) {
        f.raw = std::move(unpacked).value();
        f.bits = m.bits;
      } else {
        f.status = "size_mismatch";
      }
    } else {
      const cv::Mat view(h, w, m.bits > 8 ? CV_16UC1 : CV_8UC1, const_cast<void*>(data));
      f.raw = view.clone();
      f.bits = m.bits;
    }
  }
  arv_stream_push_buffer(m.stream, buffer);
  if (f.status != "ok") {
    ++m.stats.failed;
    return f;
  }
  m.mapping.addArrival(f.deviceTimestampNs, f.hostArrivalNs);
  const auto exposureNs = static_cast<std::int64_t>(std::llround(m.exposureUs * 1000.0));
  f.midExposureNs = m.mapping.midExposureNs(f.deviceTimestampNs, exposureNs, m.settings.timestampMarks);
  f.timestampErrorNs = m.mapping.estimatedErrorNs(f.deviceTimestampNs);
  ++m.stats.completed;
  return f;
}

Result<CameraFrame> AravisCamera::capture(std::int64_t /*exposureMidNs*/) {
  // Dropped frames are skipped; the whole wait stays within one timeout. With newestFrame, frames
  // queued behind the first one (the vision thread was busy) replace it.
  Impl& m = *impl_;
  const std::int64_t deadline = clockNs(CLOCK_MONOTONIC) + static_cast<std::int64_t>(m.settings.timeoutS * 1e9);
  if (m.index == 0 && m.settings.newestFrame) {
    // The first capture: what queued before (the consumer was not yet there) is stale.
    while (ArvBuffer* old = arv_stream_try_pop_buffer(m.stream)) {
      if (m.receive(old).status == "ok") ++m.stats.skipped;
    }
  }
  for (;;) {
    auto f = grab();
    if (!f.ok()) return f.error();
    while (ArvBuffer* next = m.settings.newestFrame ? arv_stream_try_pop_buffer(m.stream) : nullptr) {
      AravisFrame g = m.receive(next);
      if (g.status != "ok") continue;
      if (f->status == "ok") ++m.stats.skipped;
      *f = std::move(g);
    }
    if (f->status == "ok") {
      auto gray = scaleMonoToGray8(f->raw, f->bits);
      if (!gray.ok()) return m.fail(gray.error().code, gray.error().message);
      // The window the frame may have integrated light in: half the exposure, the clock mapping's
      // error estimate, and the margin for what the configured fixed delay may miss.
      const auto exposureNs = static_cast<std::int64_t>(std::llround(m.exposureUs * 1000.0));
      return CameraFrame{
          std::move(gray).value(), f->midExposureNs, m.index++,
          exposureNs / 2 + std::max<std::int64_t>(0, f->timestampErrorNs) + m.settings.timestampMarginNs};
    }
    if (clockNs(CLOCK_MONOTONIC) > deadline)
      return m.fail(HwErrc::CameraTimeout, "sent only damaged frames (" + f->status + ") for the whole timeout");
  }
}

std::string AravisCamera::describe() const {
  const Impl& m = *impl_;
  return "GenICam " + m.vendor + " " + m.model + " (serial " + m.serial + ") " + m.source + ", " + m.pixelFormat + " " +
         std::to_string(m.width) + "×" + std::to_string(m.height);
}

AravisStreamStats AravisCamera::statistics() const {
  const Impl& m = *impl_;
  AravisStreamStats s = m.stats;
  if (m.stream == nullptr) return s;
  guint64 completed = 0, failures = 0, underruns = 0;
  arv_stream_get_statistics(m.stream, &completed, &failures, &underruns);
  s.underruns = underruns;
  if (ARV_IS_GV_STREAM(m.stream)) {
    guint64 resent = 0, missing = 0;
    arv_gv_stream_get_statistics(ARV_GV_STREAM(m.stream), &resent, &missing);
    s.resentPackets = resent;
    s.missingPackets = missing;
  }
  return s;
}

Result<long long> AravisCamera::integerFeature(const std::string& name) const {
  GError* err = nullptr;
  const gint64 v = arv_camera_get_integer(impl_->camera, name.c_str(), &err);
  if (err) return impl_->fail(HwErrc::CameraConfig, "cannot read feature " + name + ": " + take(err));
  return static_cast<long long>(v);
}

Result<bool> AravisCamera::setIntegerFeature(const std::string& name, long long value) {
  GError* err = nullptr;
  arv_camera_set_integer(impl_->camera, name.c_str(), value, &err);
  if (err)
    return impl_->fail(HwErrc::CameraConfig, "refuses " + name + " = " + std::to_string(value) + ": " + take(err));
  return true;
}

namespace {

// The first of `names` the camera has (its GenICam feature for one job differs by SFNC version).
std::string firstFeature(ArvCamera* c, std::initializer_list<const char*> names) {
  for (const char* n : names) {
    GError* err = nullptr;
    const bool has = arv_camera_is_feature_available(c, n, &err);
    take(err);
    if (has) return n;
  }
  return {};
}

// Value, bounds and increment of a numeric feature (a Float or an Integer node).
GenicamNumber numberFeature(ArvCamera* c, const std::string& name, const std::string& unit) {
  GenicamNumber f;
  if (name.empty()) return f;
  f.feature = name;
  f.unit = unit;
  GError* err = nullptr;
  ArvGcNode* node = arv_device_get_feature(arv_camera_get_device(c), name.c_str());
  if (ARV_IS_GC_FLOAT(node)) {
    f.value = arv_camera_get_float(c, name.c_str(), &err);
    if (err) {
      take(err);
      return f;
    }
    arv_camera_get_float_bounds(c, name.c_str(), &f.min, &f.max, &err);
    take(err);
    f.increment = arv_camera_get_float_increment(c, name.c_str(), &err);
    // Aravis answers G_MINDOUBLE for a Float without an increment: any value in [min, max].
    if (err || !std::isfinite(f.increment) || f.increment < 1e-12) f.increment = 0;
    take(err);
    const char* u = arv_gc_float_get_unit(ARV_GC_FLOAT(node));
    if (unit.empty() && u != nullptr) f.unit = u;
  } else if (ARV_IS_GC_INTEGER(node)) {
    f.value = static_cast<double>(arv_camera_get_integer(c, name.c_str(), &err));
    if (err) {
      take(err);
      return f;
    }
    gint64 lo = 0, hi = 0;
    arv_camera_get_integer_bounds(c, name.c_str(), &lo, &hi, &err);
    take(err);
    f.min = static_cast<double>(lo), f.max = static_cast<double>(hi);
    const gint64 inc = arv_camera_get_integer_increment(c, name.c_str(), &err);
    f.increment = err || inc < 1 ? 1 : static_cast<double>(inc);
    take(err);
  } else {
    return f;
  }
  f.available = true;
  return f;
}

std::vector<std::string> takeStrings(const char** list, guint n) {
  std::vector<std::string> out;
  for (guint i = 0; list != nullptr && i < n; ++i)
    if (list[i] != nullptr) out.emplace_back(list[i]);
  g_free(static_cast<gpointer>(list));
  return out;
}

}  // namespace

GenicamFeatures AravisCamera::features() const {
  const Impl& m = *impl_;
  ArvCamera* c = m.camera;
  GenicamFeatures f;
  f.vendor = m.vendor, f.model = m.model, f.serial = m.serial;
  f.exposureUs = numberFeature(c, firstFeature(c, {"ExposureTime", "ExposureTimeAbs"}), "µs");
  f.gain = numberFeature(c, firstFeature(c, {"Gain", "GainRaw", "GainAbs"}), "");
  f.frameRateHz = numberFeature(c, firstFeature(c, {"AcquisitionFrameRate", "AcquisitionFrameRateAbs"}), "Hz");
  f.roiX = numberFeature(c, firstFeature(c, {"OffsetX"}), "px");
  f.roiY = numberFeature(c, firstFeature(c, {"OffsetY"}), "px");
  f.roiWidth = numberFeature(c, firstFeature(c, {"Width"}), "px");
  f.roiHeight = numberFeature(c, firstFeature(c, {"Height"}), "px");
  GError* err = nullptr;
  guint n = 0;
  const char** formats = arv_camera_dup_available_pixel_formats_as_strings(c, &n, &err);
  f.pixelFormat.entries = takeStrings(formats, n);
  take(err);
  const char* pf = arv_camera_get_pixel_format_as_string(c, &err);
  take(err);
  f.pixelFormat.feature = "PixelFormat";
  f.pixelFormat.value = pf != nullptr ? pf : "";
  f.pixelFormat.available = !f.pixelFormat.value.empty();
  // Trigger: TriggerMode Off is free-run; On starts each frame on TriggerSource.
  f.trigger.feature = "TriggerMode";
  f.trigger.entries = {"free"};
  n = 0;
  const char** sources = arv_camera_dup_available_trigger_sources(c, &n, &err);
  for (const std::string& src : takeStrings(sources, n))
    if (src == "Software" || src.rfind("Line", 0) == 0)  // what GenicamSource's trigger= names
      f.trigger.entries.push_back(src == "Software" ? "software" : src);
  take(err);
  const char* mode = arv_camera_get_string(c, "TriggerMode", &err);
  const bool on = !err && mode != nullptr && std::string(mode) == "On";
  take(err);
  f.trigger.value = "free";
  if (on) {
    const char* src = arv_camera_get_string(c, "TriggerSource", &err);
    if (!err && src != nullptr) f.trigger.value = std::string(src) == "Software" ? "software" : src;
    take(err);
  }
  f.trigger.available = true;
  return f;
}

std::string AravisCamera::lastError() const { return impl_->lastError; }

const DeviceClockMapping& AravisCamera::clockMapping() const { return impl_->mapping; }
std::string AravisCamera::pixelFormat() const { return impl_->pixelFormat; }
int AravisCamera::width() const { return impl_->width; }
int AravisCamera::height() const { return impl_->height; }
double AravisCamera::exposureUs() const { return impl_->exposureUs; }
bool AravisCamera::streamRealtime() const { return impl_->streamRealtime.load(std::memory_order_acquire); }
std::int64_t AravisCamera::transportDelayNs() const { return impl_->transportDelayNs; }

std::vector<AravisDeviceInfo> AravisCamera::list(const GenicamSearch& search) {
  std::lock_guard<std::mutex> lock(interfaceMutex());
  // Aravis asks only the enabled interfaces; afterwards its default again (all but Fake).
  auto enable = [](const char* id, bool on) { on ? arv_enable_interface(id) : arv_disable_interface(id); };
  if (search.fake) arv_set_fake_camera_genicam_filename(nullptr);
  enable("GigEVision", search.gigeVision);
  enable("USB3Vision", search.usb3Vision);
  enable("Fake", search.fake);
  arv_update_device_list();
  std::vector<AravisDeviceInfo> out;
  auto s = [](const char* p) { return std::string(p != nullptr ? p : ""); };
  for (unsigned i = 0; i < arv_get_n_devices(); ++i)
    out.push_back({s(arv_get_device_id(i)), s(arv_get_device_vendor(i)), s(arv_get_device_model(i)),
                   s(arv_get_device_serial_nbr(i)), s(arv_get_device_address(i)), s(arv_get_device_protocol(i))});
  enable("GigEVision", true);
  enable("USB3Vision", true);
  enable("Fake", false);
  return out;
}

}  // namespace mtp
