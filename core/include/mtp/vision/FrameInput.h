#pragma once
// Turning whatever a caller has into the 8-bit monochrome frame the estimators take.

#include <filesystem>
#include <opencv2/core/mat.hpp>

#include "mtp/base/Result.h"

namespace mtp {

/// CV_8UC1 as is; 3/4-channel 8-bit → luminance; 16-bit → scaled to the 8-bit range by its
/// maximum bit depth (value / 257); float in [0, 1] → ×255. Other types → "unsupported_format".
Result<cv::Mat> toGray8(const cv::Mat& image);

/// Reads an image file (any depth and channel count OpenCV decodes) and converts it with toGray8.
/// Errors: "unreadable" (missing, empty, truncated or not an image), "unsupported_format".
Result<cv::Mat> readGray8(const std::filesystem::path& file);

}  // namespace mtp
