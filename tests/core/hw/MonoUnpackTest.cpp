// MonoUnpack: PFNC Mono10p / Mono12p unpacked bit-exactly from known bytes (eq. MU-1), and the
// errors for a short buffer or another depth.
#include "mtp/hw/MonoUnpack.h"

#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "mtp/hw/HwErrc.h"

namespace mtp {
namespace {

std::vector<std::uint16_t> values(const cv::Mat& m) {
  std::vector<std::uint16_t> v;
  for (int r = 0; r < m.rows; ++r)
    for (int c = 0; c < m.cols; ++c) v.push_back(m.at<std::uint16_t>(r, c));
  return v;
}

TEST(MonoUnpack, Mono12pTakesTwoPixelsFromThreeBytesLowBitsFirst) {
  // p0 = 0xABC, p1 = 0x123: B0 = 0xBC, B1 = 0x3A (p1's low nibble, p0's high), B2 = 0x12.
  // p2 = 0xFFF, p3 = 0x001: B3 = 0xFF, B4 = 0x1F, B5 = 0x00.
  const std::uint8_t bytes[] = {0xBC, 0x3A, 0x12, 0xFF, 0x1F, 0x00};
  auto m = unpackMono(bytes, sizeof bytes, 2, 2, 12);
  ASSERT_TRUE(m.ok()) << m.error().message;
  EXPECT_EQ(m->type(), CV_16UC1);
  EXPECT_EQ(values(*m), (std::vector<std::uint16_t>{0xABC, 0x123, 0xFFF, 0x001}));
}

TEST(MonoUnpack, Mono10pTakesFourPixelsFromFiveBytesLowBitsFirst) {
  // p = 0x3FF, 0x000, 0x2AA, 0x155: the stream is 0x155 << 30 | 0x2AA << 20 | 0x000 << 10 | 0x3FF.
  const std::uint64_t s = (0x155ull << 30) | (0x2AAull << 20) | (0x000ull << 10) | 0x3FFull;
  std::uint8_t bytes[5];
  for (int k = 0; k < 5; ++k) bytes[k] = static_cast<std::uint8_t>(s >> (8 * k));
  EXPECT_EQ(bytes[0], 0xFF);
  EXPECT_EQ(bytes[1], 0x03);
  auto m = unpackMono(bytes, sizeof bytes, 4, 1, 10);
  ASSERT_TRUE(m.ok()) << m.error().message;
  EXPECT_EQ(values(*m), (std::vector<std::uint16_t>{0x3FF, 0x000, 0x2AA, 0x155}));
}

TEST(MonoUnpack, EveryBitOfARandomFrameSurvivesAcrossRows) {
  // An odd width: rows share bytes (no padding). Pack by eq. MU-1, unpack, compare.
  for (int bits : {10, 12}) {
    const int w = 7, h = 5;
    std::mt19937 rng(static_cast<unsigned>(bits));
    std::vector<std::uint16_t> v(static_cast<std::size_t>(w * h));
    for (auto& x : v) x = static_cast<std::uint16_t>(rng() & ((1u << bits) - 1));
    std::vector<std::uint8_t> bytes(packedMonoBytes(w, h, bits), 0);
    for (std::size_t i = 0; i < v.size(); ++i)
      for (int b = 0; b < bits; ++b)
        if ((v[i] >> b) & 1u) {
          const std::size_t bit = i * static_cast<std::size_t>(bits) + static_cast<std::size_t>(b);
          bytes[bit / 8] = static_cast<std::uint8_t>(bytes[bit / 8] | (1u << (bit % 8)));
        }
    EXPECT_EQ(bytes.size(), (static_cast<std::size_t>(w * h * bits) + 7) / 8);
    auto m = unpackMono(bytes.data(), bytes.size(), w, h, bits);
    ASSERT_TRUE(m.ok()) << m.error().message;
    EXPECT_EQ(values(*m), v) << bits << " bits";
  }
}

TEST(MonoUnpack, AShortBufferOrAnotherDepthIsRefusedSayingWhat) {
  const std::uint8_t bytes[5] = {};
  auto shortBuf = unpackMono(bytes, 4, 4, 1, 10);
  ASSERT_FALSE(shortBuf.ok());
  EXPECT_EQ(shortBuf.error().code, HwErrc::CameraFormat);
  EXPECT_NE(shortBuf.error().message.find("needs 5 bytes, got 4"), std::string::npos) << shortBuf.error().message;
  auto depth = unpackMono(bytes, 5, 4, 1, 8);
  ASSERT_FALSE(depth.ok());
  EXPECT_NE(depth.error().message.find("not 8"), std::string::npos) << depth.error().message;
  EXPECT_FALSE(unpackMono(bytes, 5, 0, 1, 10).ok());
  EXPECT_TRUE(isPackedMono("Mono12p"));
  EXPECT_FALSE(isPackedMono("Mono12"));
}

}  // namespace
}  // namespace mtp
