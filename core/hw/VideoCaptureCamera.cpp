#include "mtp/hw/VideoCaptureCamera.h"
#include "mtp/hw/HwErrc.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <future>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <thread>
#include <vector>

namespace mtp {
namespace {
constexpr double kNoLimitS = 3600.0;
}  // namespace

VideoCaptureCamera::VideoCaptureCamera(std::unique_ptr<cv::VideoCapture> cap, std::string source, double exposureS)
    : cap_(std::move(cap)), source_(std::move(source)), exposureS_(exposureS) {}

VideoCaptureCamera::~VideoCaptureCamera() = default;

Result<std::unique_ptr<VideoCaptureCamera>> VideoCaptureCamera::open(const std::string& source, double exposureS,
                                                                     double timeoutS) {
  auto cap = std::make_unique<cv::VideoCapture>();
  bool isIndex = !source.empty() && source.find_first_not_of("0123456789") == std::string::npos;
  bool ok = false;
  const auto t0 = std::chrono::steady_clock::now();
  try {
    if (timeoutS > 0) {
      const int ms = static_cast<int>(std::min(timeoutS, 3600.0) * 1000.0);
      const std::vector<int> params{cv::CAP_PROP_OPEN_TIMEOUT_MSEC, ms, cv::CAP_PROP_READ_TIMEOUT_MSEC, ms};
      ok = isIndex ? cap->open(std::stoi(source), cv::CAP_ANY, params) : cap->open(source, cv::CAP_ANY, params);
    } else {
      ok = isIndex ? cap->open(std::stoi(source)) : cap->open(source);
    }
  } catch (const cv::Exception&) {
    ok = false;
  }
  const double waitedS = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if ((!ok || !cap->isOpened()) && timeoutS > 0 && waitedS >= timeoutS) {
    char limit[32];
    std::snprintf(limit, sizeof limit, "%.1f", timeoutS);
    return Error{HwErrc::CameraTimeout, "camera '" + source + "' did not answer within " + limit + " s"};
  }
  if (!ok || !cap->isOpened())
    return Error{HwErrc::CameraOpen, "cannot open camera '" + source + "' (no such device, stream or file)"};
  return std::unique_ptr<VideoCaptureCamera>(new VideoCaptureCamera(std::move(cap), source, exposureS));
}

Result<std::unique_ptr<VideoCaptureCamera>> VideoCaptureCamera::openGstreamer(const std::string& pipeline,
                                                                              double exposureS, double timeoutS) {
  const std::string name = "gst:" + pipeline;
  // The helper owns the capture until it hands it over; after a timeout it releases it itself.
  auto promise = std::make_shared<std::promise<std::unique_ptr<cv::VideoCapture>>>();
  auto future = promise->get_future();
  std::thread([promise, pipeline] {
    auto cap = std::make_unique<cv::VideoCapture>();
    try {
      if (!cap->open(pipeline, cv::CAP_GSTREAMER) || !cap->isOpened()) cap.reset();
    } catch (const cv::Exception&) {
      cap.reset();
    }
    promise->set_value(std::move(cap));
  }).detach();
  const double limit = timeoutS > 0 ? std::min(timeoutS, 3600.0) : kNoLimitS;
  if (future.wait_for(std::chrono::duration<double>(limit)) != std::future_status::ready) {
    char text[32];
    std::snprintf(text, sizeof text, "%.1f", limit);
    return Error{HwErrc::CameraTimeout,
                 "camera '" + name + "': the GStreamer pipeline did not start within " + text + " s"};
  }
  auto cap = future.get();
  if (!cap)
    return Error{HwErrc::CameraOpen,
                 "camera '" + name +
                     "': the GStreamer pipeline does not start (unknown element, no device, caps not "
                     "negotiated, or no appsink at its end)"};
  return std::unique_ptr<VideoCaptureCamera>(new VideoCaptureCamera(std::move(cap), name, exposureS));
}

Result<CameraFrame> VideoCaptureCamera::capture(std::int64_t /*exposureMidNs*/) {
  cv::Mat frame;
  if (!cap_->read(frame) || frame.empty()) return Error{HwErrc::CameraEnd, "no more frames from '" + source_ + "'"};
  const auto now =
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch()).count();
  CameraFrame f;
  if (frame.channels() == 3)
    cv::cvtColor(frame, f.gray, cv::COLOR_BGR2GRAY);
  else if (frame.channels() == 4)
    cv::cvtColor(frame, f.gray, cv::COLOR_BGRA2GRAY);
  else
    f.gray = frame;
  if (f.gray.depth() != CV_8U) f.gray.convertTo(f.gray, CV_8U);
  f.exposureMidNs = now - static_cast<std::int64_t>(exposureS_ * 0.5e9);
  f.index = index_++;
  return f;
}

}  // namespace mtp
