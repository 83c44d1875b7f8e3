#include "AravisFakeFill.h"
#include "mtp/hw/HwErrc.h"

#include <unistd.h>

#include <cmath>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <opencv2/core.hpp>

namespace mtp::aravis_detail {
namespace {

std::int64_t monotonicNs() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

int bitsOfCode(std::uint32_t code) {
  switch (code) {
    case ARV_PIXEL_FORMAT_MONO_8:
      return 8;
    case ARV_PIXEL_FORMAT_MONO_10:
      return 10;
    case ARV_PIXEL_FORMAT_MONO_12:
      return 12;
    case ARV_PIXEL_FORMAT_MONO_16:
      return 16;
    default:
      return 0;
  }
}

// ArvFakeCameraFillPattern: runs in the camera's thread, under the fake camera's fill lock, after
// Aravis checked that the buffer holds width × height × bytes per pixel of the current format.
// ArvBuffer's public API gives its data read-only; the buffer is the camera's own to fill.
void fill(ArvBuffer* buffer, void* userData, guint32 exposureUs, guint32 /*gain*/, ArvPixelFormat pixelFormat) {
  auto* ctx = static_cast<FillContext*>(userData);
  const int bits = bitsOfCode(pixelFormat);
  const int w = arv_buffer_get_image_width(buffer), h = arv_buffer_get_image_height(buffer);
  const int x = arv_buffer_get_image_x(buffer), y = arv_buffer_get_image_y(buffer);
  auto* data = static_cast<unsigned char*>(const_cast<void*>(arv_buffer_get_data(buffer, nullptr)));
  if (bits == 0 || w <= 0 || h <= 0 || data == nullptr) return;
  const std::uint64_t n = ctx->served.load(std::memory_order_relaxed);
  // The exposure ended now: a rendered source draws the scene at its middle, t − E/2.
  const std::int64_t now = monotonicNs();
  const std::int64_t exposureNs = static_cast<std::int64_t>(exposureUs) * 1000;
  const cv::Mat& src = ctx->source->frameAt(n, now - exposureNs / 2);
  cv::Mat dst(h, w, bits == 8 ? CV_8UC1 : CV_16UC1, data);
  dst.setTo(0);
  const cv::Rect roi = cv::Rect(x, y, w, h) & cv::Rect(0, 0, src.cols, src.rows);
  if (roi.area() > 0) {
    const cv::Mat in = src(roi);
    cv::Mat out = dst(cv::Rect(roi.x - x, roi.y - y, roi.width, roi.height));
    const int srcBits = ctx->source->bits();
    if (srcBits == bits && in.type() == out.type())
      in.copyTo(out);
    else  // another depth asked of the camera: shift the source's values to it
      in.convertTo(out, out.type(), std::ldexp(1.0, bits - srcBits));
  }
  FakeFrameSource::Fate fate = FakeFrameSource::Fate::Delivered;
  if (ctx->gvCamera != nullptr) {
    fate = ctx->source->drawFate();
    const double ratio = fate == FakeFrameSource::Fate::Lost         ? 1.0
                         : fate == FakeFrameSource::Fate::Incomplete ? 0.5
                                                                     : 0.0;
    g_object_set(ctx->gvCamera, "gvsp-lost-ratio", ratio, nullptr);
  }
  // The timestamp marks the exposure's start on the camera's clock.
  const std::int64_t device = ctx->source->deviceNs(now - exposureNs);
  arv_buffer_set_timestamp(buffer, static_cast<guint64>(device));
  ctx->source->record(n, arv_buffer_get_frame_id(buffer), device, now - exposureNs / 2, fate);
  ctx->served.store(n + 1, std::memory_order_release);
}

}  // namespace

std::uint32_t monoPixelFormatCode(const std::string& name) {
  if (name == "Mono8") return ARV_PIXEL_FORMAT_MONO_8;
  if (name == "Mono10") return ARV_PIXEL_FORMAT_MONO_10;
  if (name == "Mono12") return ARV_PIXEL_FORMAT_MONO_12;
  if (name == "Mono16") return ARV_PIXEL_FORMAT_MONO_16;
  return 0;
}

Result<std::string> fakeGenicamFile() {
  static std::mutex mutex;
  static std::string path;
  std::lock_guard<std::mutex> lock(mutex);
  if (!path.empty()) return path;
  // Aravis' own description, read from a throwaway fake camera with the built-in file.
  arv_set_fake_camera_genicam_filename(nullptr);
  ArvFakeCamera* probe = arv_fake_camera_new("probe");
  if (probe == nullptr) return Error{HwErrc::CameraOpen, "Aravis cannot create a fake camera"};
  size_t size = 0;
  const char* xml = arv_fake_camera_get_genicam_xml(probe, &size);
  std::string text = xml != nullptr ? std::string(xml, size) : std::string();
  g_object_unref(probe);
  const auto en = text.find("<Enumeration Name=\"PixelFormat\"");
  const auto at = en == std::string::npos ? en : text.find("<pValue>PixelFormatRegister</pValue>", en);
  if (at == std::string::npos)
    return Error{HwErrc::CameraOpen, "Aravis' fake camera description has no PixelFormat enumeration"};
  const std::string entries = "<EnumEntry Name=\"Mono10\" NameSpace=\"Standard\"><Value>" +
                              std::to_string(ARV_PIXEL_FORMAT_MONO_10) +
                              "</Value></EnumEntry>\n\t\t<EnumEntry Name=\"Mono12\" NameSpace=\"Standard\"><Value>" +
                              std::to_string(ARV_PIXEL_FORMAT_MONO_12) + "</Value></EnumEntry>\n\t\t";
  text.insert(at, entries);
  const auto file =
      std::filesystem::temp_directory_path() / ("mtp-aravis-fake-camera-" + std::to_string(::getpid()) + ".xml");
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out << text;
  out.close();
  if (!out) return Error{HwErrc::CameraOpen, "cannot write the fake camera description '" + file.string() + "'"};
  path = file.string();
  // Aravis reads the file when it creates a fake camera; it goes with the process.
  static const struct Remover {
    std::string file;
    ~Remover() {
      std::error_code ec;
      std::filesystem::remove(file, ec);
    }
  } remover{path};
  return path;
}

void serveFromSource(ArvFakeCamera* camera, FillContext* context, double frameRateHz, double exposureUs) {
  const FakeFrameSource& s = *context->source;
  arv_fake_camera_write_register(camera, ARV_FAKE_CAMERA_REGISTER_SENSOR_WIDTH, static_cast<guint32>(s.width()));
  arv_fake_camera_write_register(camera, ARV_FAKE_CAMERA_REGISTER_SENSOR_HEIGHT, static_cast<guint32>(s.height()));
  arv_fake_camera_write_register(camera, ARV_FAKE_CAMERA_REGISTER_WIDTH, static_cast<guint32>(s.width()));
  arv_fake_camera_write_register(camera, ARV_FAKE_CAMERA_REGISTER_HEIGHT, static_cast<guint32>(s.height()));
  arv_fake_camera_write_register(camera, ARV_FAKE_CAMERA_REGISTER_X_OFFSET, 0);
  arv_fake_camera_write_register(camera, ARV_FAKE_CAMERA_REGISTER_Y_OFFSET, 0);
  arv_fake_camera_write_register(camera, ARV_FAKE_CAMERA_REGISTER_PIXEL_FORMAT, monoPixelFormatCode(s.pixelFormat()));
  if (frameRateHz > 0)
    arv_fake_camera_write_register(camera, ARV_FAKE_CAMERA_REGISTER_ACQUISITION_FRAME_PERIOD_US,
                                   static_cast<guint32>(std::llround(1e6 / frameRateHz)));
  if (exposureUs > 0)
    arv_fake_camera_write_register(camera, ARV_FAKE_CAMERA_REGISTER_EXPOSURE_TIME_US,
                                   static_cast<guint32>(std::llround(exposureUs)));
  arv_fake_camera_set_fill_pattern(camera, &fill, context);
}

}  // namespace mtp::aravis_detail
