#include "mtp/hw/MonoUnpack.h"

#include "mtp/hw/HwErrc.h"
#include "mtp/hw/MonoDepth.h"

namespace mtp {

bool isPackedMono(const std::string& pixelFormat) { return pixelFormat == "Mono10p" || pixelFormat == "Mono12p"; }

Result<int> cameraMonoBits(const std::string& pixelFormat) {
  if (pixelFormat == "Mono10p") return 10;
  if (pixelFormat == "Mono12p") return 12;
  auto bits = monoFormatBits(pixelFormat);
  if (bits.ok()) return bits;
  return Error{
      HwErrc::CameraFormat,
      "pixel format '" + pixelFormat + "' is not one of Mono8, Mono10, Mono12, Mono16, Mono10p, Mono12p (monochrome)"};
}

std::uint32_t monoPfncCode(const std::string& pixelFormat) {
  // GenICam PFNC: mono, bits per pixel in bits 16..23, the format's id in the low 16 bits.
  if (pixelFormat == "Mono8") return 0x01080001u;
  if (pixelFormat == "Mono10") return 0x01100003u;
  if (pixelFormat == "Mono12") return 0x01100005u;
  if (pixelFormat == "Mono16") return 0x01100007u;
  if (pixelFormat == "Mono10p") return 0x010A0046u;
  if (pixelFormat == "Mono12p") return 0x010C0047u;
  return 0;
}

std::size_t packedMonoBytes(int width, int height, int bits) {
  if (width <= 0 || height <= 0 || bits <= 0) return 0;
  const std::size_t nbits =
      static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * static_cast<std::size_t>(bits);
  return (nbits + 7) / 8;
}

Result<cv::Mat> unpackMono(const std::uint8_t* data, std::size_t size, int width, int height, int bits) {
  if (bits != 10 && bits != 12)
    return Error{HwErrc::CameraFormat, "packed mono frames have 10 or 12 bits per pixel, not " + std::to_string(bits)};
  if (width <= 0 || height <= 0)
    return Error{HwErrc::CameraFormat,
                 "a packed frame of " + std::to_string(width) + " x " + std::to_string(height) + " px has no pixels"};
  const std::size_t needed = packedMonoBytes(width, height, bits);
  if (data == nullptr || size < needed)
    return Error{HwErrc::CameraFormat, "a " + std::to_string(width) + " x " + std::to_string(height) + " Mono" +
                                           std::to_string(bits) + "p frame needs " + std::to_string(needed) +
                                           " bytes, got " + std::to_string(data == nullptr ? 0 : size)};
  cv::Mat out(height, width, CV_16UC1);
  const std::uint32_t mask = (1u << bits) - 1u;
  // Eq. MU-1: a 32-bit window over the stream, refilled a byte at a time (LSB first).
  std::uint32_t window = 0;
  int have = 0;
  std::size_t next = 0;
  for (int r = 0; r < height; ++r) {
    auto* row = out.ptr<std::uint16_t>(r);
    for (int c = 0; c < width; ++c) {
      while (have < bits) {
        window |= static_cast<std::uint32_t>(data[next++]) << have;
        have += 8;
      }
      row[c] = static_cast<std::uint16_t>(window & mask);
      window >>= bits;
      have -= bits;
    }
  }
  return out;
}

}  // namespace mtp
