#include "mtp/vision/FrameInput.h"

#include <fstream>
#include <iterator>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

namespace mtp {

Result<cv::Mat> toGray8(const cv::Mat& image) {
  if (image.empty()) return Result<cv::Mat>::fail("unreadable", "empty image");
  if (image.dims != 2) return Result<cv::Mat>::fail("unsupported_format", "image is not two-dimensional");
  cv::Mat gray;
  const int ch = image.channels();
  if (ch == 1) {
    gray = image;
  } else if (ch == 3) {
    cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
  } else if (ch == 4) {
    cv::cvtColor(image, gray, cv::COLOR_BGRA2GRAY);
  } else {
    return Result<cv::Mat>::fail("unsupported_format", std::to_string(ch) + "-channel image");
  }
  switch (gray.depth()) {
    case CV_8U: return gray;
    case CV_16U: {
      cv::Mat out;
      gray.convertTo(out, CV_8U, 1.0 / 257.0);
      return out;
    }
    case CV_32F:
    case CV_64F: {
      cv::Mat out;
      gray.convertTo(out, CV_8U, 255.0);
      return out;
    }
    default:
      return Result<cv::Mat>::fail("unsupported_format", "pixel depth is not 8-bit, 16-bit or float");
  }
}

Result<cv::Mat> readGray8(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return Result<cv::Mat>::fail("unreadable", "cannot open " + file.string());
  const std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (bytes.empty()) return Result<cv::Mat>::fail("unreadable", "empty file " + file.string());
  cv::Mat img;
  try {
    img = cv::imdecode(bytes, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    return Result<cv::Mat>::fail("unreadable", "cannot decode " + file.string() + ": " + e.what());
  }
  if (img.empty()) return Result<cv::Mat>::fail("unreadable", "not a decodable image (or truncated): " + file.string());
  return toGray8(img);
}

}  // namespace mtp
