#pragma once
// Packed monochrome pixel formats of GenICam's PFNC, unpacked to 16-bit words without losing a
// bit: Mono10p (4 pixels in 5 bytes) and Mono12p (2 pixels in 3 bytes). PFNC packs a frame as one
// little-endian bit stream, least-significant bit first: pixel i holds bits [i·b, (i+1)·b) of
//   S = Σ_k byte_k · 2^(8k)                                                              (MU-1)
// so that, for Mono12p, p0 = B0 | (B1 & 0x0F) << 8 and p1 = B1 >> 4 | B2 << 4; for Mono10p,
// p0 = B0 | (B1 & 0x03) << 8, p1 = B1 >> 2 | (B2 & 0x0F) << 6, p2 = B2 >> 4 | (B3 & 0x3F) << 4,
// p3 = B3 >> 6 | B4 << 2. Rows follow each other in the stream without padding. (The older GigE
// Vision "Mono12Packed" orders its bits otherwise and is not taken.)

#include <cstddef>
#include <cstdint>
#include <opencv2/core/mat.hpp>
#include <string>

#include "mtp/base/Result.h"

namespace mtp {

/// True for "Mono10p" and "Mono12p".
bool isPackedMono(const std::string& pixelFormat);

/// Significant bits of a camera's mono pixel format: the unpacked ones of monoFormatBits
/// (MonoDepth.h) and Mono10p (10), Mono12p (12); error HwErrc::CameraFormat naming it otherwise.
Result<int> cameraMonoBits(const std::string& pixelFormat);

/// The PFNC code of a mono pixel format name (Mono8, Mono10, Mono12, Mono16, Mono10p, Mono12p);
/// 0 for others.
std::uint32_t monoPfncCode(const std::string& pixelFormat);

/// Bytes of a width × height frame of `bits` per pixel packed by eq. MU-1: ⌈w·h·b / 8⌉.
std::size_t packedMonoBytes(int width, int height, int bits);

/// The `bits`-bit (10 or 12) packed frame in `data` (at least packedMonoBytes bytes) as CV_16UC1,
/// each value least-significant-bit aligned (0 .. 2^bits − 1). Error HwErrc::CameraFormat naming
/// what is wrong (bits not 10 or 12, a non-positive size, too few bytes).
Result<cv::Mat> unpackMono(const std::uint8_t* data, std::size_t size, int width, int height, int bits);

}  // namespace mtp
