#include "mtp/hw/MonoDepth.h"
#include "mtp/hw/HwErrc.h"

namespace mtp {

Result<int> monoFormatBits(const std::string& pixelFormat) {
  if (pixelFormat == "Mono8") return 8;
  if (pixelFormat == "Mono10") return 10;
  if (pixelFormat == "Mono12") return 12;
  if (pixelFormat == "Mono16") return 16;
  return Error{HwErrc::CameraFormat,
               "pixel format '" + pixelFormat + "' is not one of Mono8, Mono10, Mono12, Mono16 (unpacked monochrome)"};
}

Result<cv::Mat> scaleMonoToGray8(const cv::Mat& raw, int bits) {
  if (raw.empty() || raw.channels() != 1) return Error{HwErrc::CameraFormat, "frame is empty or not single-channel"};
  if (raw.depth() == CV_8U && bits == 8) return raw;
  if (raw.depth() != CV_16U || bits < 9 || bits > 16)
    return Error{HwErrc::CameraFormat, "a " + std::to_string(bits) + "-bit frame must come in 16-bit words"};
  // cv::Mat::convertTo rounds to nearest and saturates: round(v · 2^(8−b)) (eq. MD-1).
  cv::Mat out;
  raw.convertTo(out, CV_8U, 1.0 / static_cast<double>(1 << (bits - 8)));
  return out;
}

}  // namespace mtp
