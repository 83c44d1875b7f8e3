#include "mtp/vision/FrameInput.h"
#include "mtp/vision/VisionErrc.h"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <iterator>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string_view>
#include <vector>

namespace mtp {

Result<cv::Mat> toGray8(const cv::Mat& image) {
  if (image.empty()) return Result<cv::Mat>::fail(VisionErrc::Unreadable, "empty image");
  if (image.dims != 2) return Result<cv::Mat>::fail(VisionErrc::UnsupportedFormat, "image is not two-dimensional");
  cv::Mat gray;
  const int ch = image.channels();
  if (ch == 1) {
    gray = image;
  } else if (ch == 3) {
    cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
  } else if (ch == 4) {
    cv::cvtColor(image, gray, cv::COLOR_BGRA2GRAY);
  } else {
    return Result<cv::Mat>::fail(VisionErrc::UnsupportedFormat, std::to_string(ch) + "-channel image");
  }
  switch (gray.depth()) {
    case CV_8U:
      return gray;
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
      return Result<cv::Mat>::fail(VisionErrc::UnsupportedFormat, "pixel depth is not 8-bit, 16-bit or float");
  }
}

namespace {
// Signatures of the formats decodeGray8 accepts (the first bytes of the file). cv::imdecode gives the
// buffer to the first of its decoders whose signature check passes, in the order BMP, HDR, JPEG,
// WebP, SunRaster, PxM, PAM, PFM, TIFF, PNG, DICOM (GDCM), JPEG 2000, EXR, GDAL; a buffer whose own
// decoder's check is stricter than the prefix seen here (WebP parses its first 32 bytes, PxM needs
// white space after "Pn") falls through to the later ones, and DICOM ("DICM" at byte 128) and GDAL's
// DTED ("DTED" at byte 140) look past the start: those markers are refused whatever the prefix
// (foreignMarker; GDCM aborts the process on some such files).
bool bytesAt(std::span<const unsigned char> b, std::size_t offset, std::string_view sig) {
  return b.size() >= offset + sig.size() &&
         std::equal(sig.begin(), sig.end(), b.begin() + static_cast<std::ptrdiff_t>(offset),
                    [](char c, unsigned char x) { return static_cast<unsigned char>(c) == x; });
}

bool foreignMarker(std::span<const unsigned char> b) {
  using namespace std::string_view_literals;
  return bytesAt(b, 128, "DICM"sv) || bytesAt(b, 140, "DTED"sv);
}

bool isCameraFrameFormat(std::span<const unsigned char> b) {
  auto at = [&](std::size_t offset, std::string_view sig) { return bytesAt(b, offset, sig); };
  using namespace std::string_view_literals;
  if (at(0, "\x89PNG\r\n\x1a\n"sv) || at(0, "\xff\xd8\xff"sv) || at(0, "II*\0"sv) || at(0, "MM\0*"sv) || at(0, "BM"sv))
    return true;
  if (b.size() >= 3 && b[0] == 'P' && b[1] >= '1' && b[1] <= '6' && std::isspace(b[2])) return true;  // PBM/PGM/PPM
  return at(0, "RIFF"sv) && at(8, "WEBP"sv);
}
}  // namespace

Result<cv::Mat> decodeGray8(std::span<const unsigned char> bytes, const std::string& name) {
  if (bytes.empty()) return Result<cv::Mat>::fail(VisionErrc::Unreadable, "empty file " + name);
  if (!isCameraFrameFormat(bytes))
    return Result<cv::Mat>::fail(VisionErrc::Unreadable,
                                 "not a PNG, JPEG, TIFF, BMP, PNM or WebP image (file signature): " + name);
  if (foreignMarker(bytes))
    return Result<cv::Mat>::fail(VisionErrc::Unreadable,
                                 "carries a DICOM or DTED marker (byte 128/140) that OpenCV would decode as "
                                 "such, not as the image its signature names: " +
                                     name);
  cv::Mat img;
  try {
    img = cv::imdecode(cv::Mat(1, static_cast<int>(bytes.size()), CV_8UC1, const_cast<unsigned char*>(bytes.data())),
                       cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    return Result<cv::Mat>::fail(VisionErrc::Unreadable, "cannot decode " + name + ": " + e.what());
  }
  if (img.empty())
    return Result<cv::Mat>::fail(VisionErrc::Unreadable, "not a decodable image (or truncated): " + name);
  return toGray8(img);
}

Result<cv::Mat> readGray8(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return Result<cv::Mat>::fail(VisionErrc::Unreadable, "cannot open " + file.string());
  const std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return decodeGray8(bytes, file.string());
}

}  // namespace mtp
