#include "mtp/vision/FrameInput.h"

#include <algorithm>
#include <fstream>
#include <iterator>
#include <string_view>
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

namespace {
// Signatures of the formats decodeGray8 accepts (the first bytes of the file).
bool isCameraFrameFormat(std::span<const unsigned char> b) {
  auto starts = [&](std::string_view sig) {
    return b.size() >= sig.size() && std::equal(sig.begin(), sig.end(), b.begin(),
                                                [](char c, unsigned char x) { return static_cast<unsigned char>(c) == x; });
  };
  using namespace std::string_view_literals;
  if (starts("\x89PNG\r\n\x1a\n"sv) || starts("\xff\xd8\xff"sv) || starts("II*\0"sv) || starts("MM\0*"sv) ||
      starts("BM"sv))
    return true;
  if (b.size() >= 2 && b[0] == 'P' && b[1] >= '1' && b[1] <= '6') return true;  // PBM/PGM/PPM
  return b.size() >= 12 && starts("RIFF"sv) && std::equal(b.begin() + 8, b.begin() + 12, "WEBP");
}
}  // namespace

Result<cv::Mat> decodeGray8(std::span<const unsigned char> bytes, const std::string& name) {
  if (bytes.empty()) return Result<cv::Mat>::fail("unreadable", "empty file " + name);
  if (!isCameraFrameFormat(bytes))
    return Result<cv::Mat>::fail("unreadable", "not a PNG, JPEG, TIFF, BMP, PNM or WebP image (file signature): " + name);
  cv::Mat img;
  try {
    img = cv::imdecode(cv::Mat(1, static_cast<int>(bytes.size()), CV_8UC1, const_cast<unsigned char*>(bytes.data())),
                       cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    return Result<cv::Mat>::fail("unreadable", "cannot decode " + name + ": " + e.what());
  }
  if (img.empty()) return Result<cv::Mat>::fail("unreadable", "not a decodable image (or truncated): " + name);
  return toGray8(img);
}

Result<cv::Mat> readGray8(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return Result<cv::Mat>::fail("unreadable", "cannot open " + file.string());
  const std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return decodeGray8(bytes, file.string());
}

}  // namespace mtp
