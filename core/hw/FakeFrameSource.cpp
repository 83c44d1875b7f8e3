#include "mtp/hw/FakeFrameSource.h"

#include <algorithm>
#include <cmath>
#include <ctime>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "mtp/hw/HwErrc.h"
#include "mtp/hw/MonoDepth.h"

namespace mtp {
namespace {
std::int64_t monotonicNs() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}
const char* fateName(FakeFrameSource::Fate f) {
  switch (f) {
    case FakeFrameSource::Fate::Delivered:
      return "delivered";
    case FakeFrameSource::Fate::Lost:
      return "lost";
    case FakeFrameSource::Fate::Incomplete:
      return "incomplete";
  }
  return "?";
}
}  // namespace

FakeFrameSource::FakeFrameSource(std::vector<cv::Mat> frames, std::string pixelFormat, int bits, const Options& options)
    : frames_(std::move(frames)),
      pixelFormat_(std::move(pixelFormat)),
      bits_(bits),
      opt_(options),
      hostStartNs_(monotonicNs()),
      rng_(options.seed) {}

Result<std::unique_ptr<FakeFrameSource>> FakeFrameSource::fromFrames(std::vector<cv::Mat> frames,
                                                                     const std::string& pixelFormat,
                                                                     const Options& options) {
  auto bits = monoFormatBits(pixelFormat);
  if (!bits.ok()) return bits.error();
  if (frames.empty()) return Error{HwErrc::CameraFormat, "a fake camera needs at least one frame"};
  if (!(options.lostRatio >= 0 && options.lostRatio <= 1))
    return Error{HwErrc::CameraFormat, "lost ratio must be in [0, 1]"};
  if (!std::isfinite(options.driftPpm) || std::abs(options.driftPpm) > 1e5)
    return Error{HwErrc::CameraFormat, "clock drift must be within ±100000 ppm"};
  const int type = *bits == 8 ? CV_8UC1 : CV_16UC1;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const cv::Mat& f = frames[i];
    if (f.type() != type)
      return Error{HwErrc::CameraFormat, "frame " + std::to_string(i) + " is not " +
                                             (type == CV_8UC1 ? "8-bit" : "16-bit") + " mono as " + pixelFormat +
                                             " needs"};
    if (f.size() != frames.front().size())
      return Error{HwErrc::CameraFormat, "frame " + std::to_string(i) + " is " + std::to_string(f.cols) + "×" +
                                             std::to_string(f.rows) + ", the first one " +
                                             std::to_string(frames.front().cols) + "×" +
                                             std::to_string(frames.front().rows)};
    if (*bits > 8 && *bits < 16) {
      double mx = 0;
      cv::minMaxLoc(f, nullptr, &mx);
      if (mx >= static_cast<double>(1 << *bits))
        return Error{HwErrc::CameraFormat, "frame " + std::to_string(i) + " has values above " +
                                               std::to_string((1 << *bits) - 1) + ", the largest " + pixelFormat +
                                               " holds"};
    }
    if (!f.isContinuous()) frames[i] = f.clone();
  }
  return std::unique_ptr<FakeFrameSource>(new FakeFrameSource(std::move(frames), pixelFormat, *bits, options));
}

Result<std::unique_ptr<FakeFrameSource>> FakeFrameSource::rendered(int width, int height,
                                                                   const std::string& pixelFormat, Renderer render,
                                                                   const Options& options) {
  if (!render) return Error{HwErrc::CameraFormat, "a rendered fake camera needs a renderer"};
  if (width < 1 || height < 1 || width > 16384 || height > 16384)
    return Error{HwErrc::CameraFormat, "a rendered fake camera's frame must be 1–16384 px per side, not " +
                                           std::to_string(width) + "×" + std::to_string(height)};
  auto bits = monoFormatBits(pixelFormat);
  if (!bits.ok()) return bits.error();
  // One black frame: the buffer frameAt() draws into (and what is served before the first draw).
  std::vector<cv::Mat> frames{cv::Mat::zeros(height, width, *bits == 8 ? CV_8UC1 : CV_16UC1)};
  auto r = fromFrames(std::move(frames), pixelFormat, options);
  if (!r.ok()) return r.error();
  (*r)->render_ = std::move(render);
  return r;
}

const cv::Mat& FakeFrameSource::frameAt(std::uint64_t n, std::int64_t midExposureNs) {
  if (!render_) return frame(n);
  cv::Mat& out = frames_.front();
  const cv::Size size = out.size();
  const int type = out.type();
  render_(midExposureNs, out);
  if (out.size() != size || out.type() != type || !out.isContinuous()) out = cv::Mat::zeros(size, type);
  return out;
}

Result<std::unique_ptr<FakeFrameSource>> FakeFrameSource::fromFolder(const std::filesystem::path& folder,
                                                                     const std::string& pixelFormat,
                                                                     const Options& options) {
  std::error_code ec;
  if (!std::filesystem::is_directory(folder, ec))
    return Error{HwErrc::CameraOpen, "frame folder '" + folder.string() + "' does not exist"};
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(folder, ec)) {
    std::string ext = e.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    if (ext == ".png" || ext == ".tif" || ext == ".tiff" || ext == ".pgm") files.push_back(e.path());
  }
  if (files.empty())
    return Error{HwErrc::CameraOpen, "frame folder '" + folder.string() + "' holds no PNG/TIFF/PGM images"};
  std::sort(files.begin(), files.end());
  std::vector<cv::Mat> frames;
  for (const auto& f : files) {
    cv::Mat m;
    try {
      m = cv::imread(f.string(), cv::IMREAD_UNCHANGED);
    } catch (const cv::Exception&) {
      m.release();
    }
    if (m.empty()) return Error{HwErrc::CameraOpen, "cannot read frame '" + f.string() + "'"};
    if (m.channels() != 1 || (m.depth() != CV_8U && m.depth() != CV_16U))
      return Error{HwErrc::CameraFormat, "frame '" + f.string() + "' is not 8- or 16-bit monochrome"};
    frames.push_back(std::move(m));
  }
  std::string format = pixelFormat;
  if (format.empty()) format = frames.front().depth() == CV_8U ? "Mono8" : "Mono16";
  auto r = fromFrames(std::move(frames), format, options);
  if (!r.ok()) return Error{r.error().code, "frames of '" + folder.string() + "': " + r.error().message};
  return r;
}

std::int64_t FakeFrameSource::deviceNs(std::int64_t hostNs) const {
  const double dt = static_cast<double>(hostNs - hostStartNs_);
  return opt_.deviceStartNs + static_cast<std::int64_t>(std::llround(dt * (1.0 + opt_.driftPpm * 1e-6)));
}

FakeFrameSource::Fate FakeFrameSource::drawFate() {
  if (opt_.lostRatio <= 0) return Fate::Delivered;
  std::uniform_real_distribution<double> u(0, 1);
  if (u(rng_) >= opt_.lostRatio) return Fate::Delivered;
  return u(rng_) < 0.5 ? Fate::Lost : Fate::Incomplete;
}

Result<bool> FakeFrameSource::logTruthTo(const std::filesystem::path& file) {
  truth_.open(file, std::ios::out | std::ios::trunc);
  if (!truth_) return Error{HwErrc::Io, "cannot write the truth log '" + file.string() + "'"};
  return true;
}

void FakeFrameSource::record(std::uint64_t n, std::uint64_t frameId, std::int64_t deviceNs, std::int64_t trueMidNs,
                             Fate fate) {
  if (!truth_.is_open()) return;
  truth_ << "{\"n\":" << n << ",\"frame_id\":" << frameId << ",\"device_timestamp\":" << deviceNs
         << ",\"true_mid_exposure_ns\":" << trueMidNs << ",\"fate\":\"" << fateName(fate) << "\"}\n";
  truth_.flush();
}

}  // namespace mtp
