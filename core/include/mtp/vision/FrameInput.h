#pragma once
// Turning whatever a caller has into the 8-bit monochrome frame the estimators take.

#include <filesystem>
#include <opencv2/core/mat.hpp>
#include <span>
#include <string>

#include "mtp/base/Result.h"

namespace mtp {

/// CV_8UC1 as is; 3/4-channel 8-bit → luminance; 16-bit → scaled to the 8-bit range by its
/// maximum bit depth (value / 257); float in [0, 1] → ×255. Other types → VisionErrc::UnsupportedFormat.
Result<cv::Mat> toGray8(const cv::Mat& image);

/// Decodes an encoded camera frame and converts it with toGray8. Only the formats a camera frame
/// comes in are decoded, recognised by their signature: PNG, JPEG, TIFF, BMP, PNM (P1–P6) and
/// WebP. Anything else is VisionErrc::Unreadable without being handed to OpenCV's other decoders (its DICOM
/// decoder aborts the process on malformed input). `name` names the source in messages.
/// Errors: VisionErrc::Unreadable (empty, not one of those formats, truncated or corrupt),
/// VisionErrc::UnsupportedFormat (decoded, but a pixel type toGray8 does not take).
Result<cv::Mat> decodeGray8(std::span<const unsigned char> bytes, const std::string& name);

/// Reads an image file with decodeGray8 (any depth and channel count of those formats).
/// Errors: VisionErrc::Unreadable (missing, empty, truncated or not an image), VisionErrc::UnsupportedFormat.
Result<cv::Mat> readGray8(const std::filesystem::path& file);

}  // namespace mtp
