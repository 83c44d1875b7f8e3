#include "mtp/hw/HwErrc.h"
#include "mtp/hw/MonoDepth.h"

#include <gtest/gtest.h>

namespace mtp {
namespace {

TEST(MonoDepth, DeepFramesKeepTheirEightMostSignificantUsedBits) {
  cv::Mat m12 = (cv::Mat_<std::uint16_t>(1, 5) << 0, 7, 8, 2048, 4095);
  auto g = scaleMonoToGray8(m12, 12);
  ASSERT_TRUE(g.ok());
  ASSERT_EQ(g->type(), CV_8UC1);
  EXPECT_EQ(g->at<std::uint8_t>(0, 0), 0);
  EXPECT_EQ(g->at<std::uint8_t>(0, 1), 0);    // 7/16 rounds down
  EXPECT_EQ(g->at<std::uint8_t>(0, 2), 0);    // 8/16 = 0.5 rounds to even
  EXPECT_EQ(g->at<std::uint8_t>(0, 3), 128);  // v/257 would give 8
  EXPECT_EQ(g->at<std::uint8_t>(0, 4), 255);
  cv::Mat m10 = (cv::Mat_<std::uint16_t>(1, 2) << 1023, 512);
  EXPECT_EQ(scaleMonoToGray8(m10, 10)->at<std::uint8_t>(0, 0), 255);
  EXPECT_EQ(scaleMonoToGray8(m10, 10)->at<std::uint8_t>(0, 1), 128);
  cv::Mat m8 = (cv::Mat_<std::uint8_t>(1, 2) << 3, 250);
  auto same = scaleMonoToGray8(m8, 8);
  ASSERT_TRUE(same.ok());
  EXPECT_EQ(same->data, m8.data);  // 8-bit frames are not copied
}

TEST(MonoDepth, OtherFormatsAreRefusedByName) {
  EXPECT_EQ(*monoFormatBits("Mono12"), 12);
  auto bad = monoFormatBits("Mono12Packed");
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().code, HwErrc::CameraFormat);
  EXPECT_NE(bad.error().message.find("Mono12Packed"), std::string::npos);
  EXPECT_FALSE(scaleMonoToGray8(cv::Mat(2, 2, CV_8UC3), 8).ok());
  EXPECT_FALSE(scaleMonoToGray8(cv::Mat(2, 2, CV_8UC1), 12).ok());
}

}  // namespace
}  // namespace mtp
