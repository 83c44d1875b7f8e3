#pragma once
// Monochrome pixel depths of machine-vision cameras (GenICam PFNC Mono8, Mono10, Mono12, Mono16:
// the 10/12-bit ones unpacked, least-significant-bit aligned in 16-bit words) and their scaling to
// the estimators' input. The estimators take 8-bit frames (vision/FrameInput toGray8), so a deeper
// frame keeps its 8 most significant *used* bits: v8 = round(v / 2^(b−8)), saturated at 255
// (eq. MD-1). FrameInput's generic 16-bit rule (v / 257) would map a 12-bit frame's 0..4095 to
// 0..15 and drop 4 of the bits the estimator can use.

#include <opencv2/core/mat.hpp>
#include <string>

#include "mtp/base/Result.h"

namespace mtp {

/// Significant bits per pixel of a mono pixel format name ("Mono8" 8, "Mono10" 10, "Mono12" 12,
/// "Mono16" 16); error HwErrc::CameraFormat naming it for anything else (packed, colour, Bayer).
Result<int> monoFormatBits(const std::string& pixelFormat);

/// `raw` (CV_8UC1 with bits = 8, CV_16UC1 with bits 9..16) scaled to CV_8UC1 by eq. MD-1; a
/// CV_8UC1 frame is returned as is (shared data). Error HwErrc::CameraFormat for other types.
Result<cv::Mat> scaleMonoToGray8(const cv::Mat& raw, int bits);

}  // namespace mtp
