#include "mtp/vision/FrameInput.h"
#include "mtp/vision/VisionErrc.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <opencv2/imgcodecs.hpp>
#include <vector>

namespace {

std::vector<unsigned char> encode(const cv::Mat& m, const char* ext) {
  std::vector<unsigned char> out;
  EXPECT_TRUE(cv::imencode(ext, m, out));
  return out;
}

cv::Mat ramp(int type, double scale) {
  cv::Mat m(24, 32, type);
  for (int v = 0; v < m.rows; ++v)
    for (int u = 0; u < m.cols; ++u) {
      const double x = scale * (u + 32 * v) / (32.0 * 24.0);
      if (type == CV_8UC1)
        m.at<std::uint8_t>(v, u) = static_cast<std::uint8_t>(x);
      else
        m.at<std::uint16_t>(v, u) = static_cast<std::uint16_t>(x);
    }
  return m;
}

TEST(FrameInputTest, DecodesTheCameraFrameFormats) {
  const cv::Mat g8 = ramp(CV_8UC1, 255);
  for (const char* ext : {".png", ".bmp", ".pgm", ".tif"}) {
    auto r = mtp::decodeGray8(encode(g8, ext), ext);
    ASSERT_TRUE(r.ok()) << ext << ": " << r.error().message;
    EXPECT_EQ(r->type(), CV_8UC1);
    EXPECT_EQ(cv::norm(*r, g8, cv::NORM_INF), 0) << ext;
  }
  // 16-bit PNG: scaled by 1/257 into 8 bits.
  auto r16 = mtp::decodeGray8(encode(ramp(CV_16UC1, 65535), ".png"), "16-bit");
  ASSERT_TRUE(r16.ok());
  EXPECT_EQ(r16->type(), CV_8UC1);
  EXPECT_NEAR(r16->at<std::uint8_t>(23, 31), 255, 1);
}

TEST(FrameInputTest, RefusesOtherFormatsWithoutDecodingThem) {
  // A fuzzer-found file with a DICOM marker: OpenCV's GDCM decoder aborts the process on it.
  const std::vector<unsigned char> dicomLike = {
      0xff, 0x4f, 0xff, 0x51, 0x0d, 0x0a, 0x1a, 0x0a, 0x00, 0x00, 0x3c, 0x47, 0x44, 0x41, 0x4c, 0x5f, 0x57,
      0x4d, 0x54, 0x53, 0x45, 0xaf, 0xe6, 0x92, 0x59, 0x80, 0x11, 0x2c, 0x19, 0xd1, 0x90, 0x60, 0xb4, 0x08,
      0x12, 0xd0, 0xb1, 0x57, 0x86, 0x44, 0x0a, 0xac, 0x3c, 0x92, 0x32, 0x8d, 0x62, 0xf9, 0x00, 0x00, 0x00,
      0x89, 0xac, 0xfd, 0x1c, 0x05, 0xb1, 0xba, 0xbd, 0xb9, 0x4b, 0xaa, 0xcd, 0xf5, 0x9a, 0x5b, 0x1d, 0xde,
      0x4d, 0x6c, 0x6e, 0x7e, 0x4e, 0x49, 0x54, 0x46, 0x56, 0x9e, 0x86, 0x85, 0xec, 0xdb, 0x89, 0xc9, 0x63,
      0xd6, 0x82, 0x4a, 0xad, 0x02, 0x16, 0x31, 0x49, 0x8f, 0xda, 0xa1, 0x33, 0x81, 0x93, 0x8c, 0x8e, 0x31,
      0x24, 0xd3, 0x40, 0x3b, 0xe7, 0x91, 0xd8, 0x7b, 0x9f, 0x4d, 0x29, 0x95, 0xd2, 0x23, 0x1a, 0x46, 0x2f,
      0xd9, 0xea, 0x24, 0x6f, 0x9d, 0x48, 0x35, 0xb8, 0xc0, 0x44, 0x49, 0x43, 0x4d, 0xf0, 0x4e, 0x82};
  auto r = mtp::decodeGray8(dicomLike, "crash.bin");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, mtp::VisionErrc::Unreadable);
  EXPECT_NE(r.error().message.find("crash.bin"), std::string::npos);
  // Prefixes OpenCV's own decoders reject (PGM magic without white space, a WebP header that does
  // not parse) fall through to its DICOM decoder when "DICM" sits at byte 128.
  using namespace std::string_literals;
  for (const std::string& prefix : {"P5x"s, "RIFF\x10\0\0\0WEBPVP8 "s}) {
    std::vector<unsigned char> b(200, 0x41);
    std::copy(prefix.begin(), prefix.end(), b.begin());
    std::copy_n("DICM", 4, b.begin() + 128);
    auto m = mtp::decodeGray8(b, "marked.pgm");
    ASSERT_FALSE(m.ok()) << prefix;
    EXPECT_EQ(m.error().code, mtp::VisionErrc::Unreadable);
    EXPECT_TRUE(m.error().message.find("file signature") != std::string::npos ||
                m.error().message.find("DICOM") != std::string::npos)
        << m.error().message;
  }
  const std::vector<unsigned char> text = {'h', 'e', 'l', 'l', 'o'};
  EXPECT_EQ(mtp::decodeGray8(text, "t").error().code, mtp::VisionErrc::Unreadable);
}

TEST(FrameInputTest, EmptyAndTruncatedFilesAreUnreadable) {
  EXPECT_EQ(mtp::decodeGray8({}, "e").error().code, mtp::VisionErrc::Unreadable);
  std::vector<unsigned char> png = encode(ramp(CV_8UC1, 255), ".png");
  png.resize(png.size() / 3);
  auto r = mtp::decodeGray8(png, "cut.png");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, mtp::VisionErrc::Unreadable);
  EXPECT_EQ(mtp::readGray8("/nonexistent/frame.png").error().code, mtp::VisionErrc::Unreadable);
}

}  // namespace
