#pragma once
// The frame checks every estimator shares (FrameInput): empty, 16-bit without conversion, too small,
// blank, saturated and pure-noise frames come back with their error codes.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include "mtp/vision/VisionErrc.h"

template <typename Estimator>
void expectCommonBadFramesRefused(Estimator& est) {
  EXPECT_EQ(est.estimate(cv::Mat()).error().code, mtp::VisionErrc::BadFormat);
  EXPECT_EQ(est.estimate(cv::Mat(480, 640, CV_16UC1, cv::Scalar(0))).error().code, mtp::VisionErrc::BadFormat);
  EXPECT_EQ(est.estimate(cv::Mat(16, 16, CV_8UC1, cv::Scalar(0))).error().code, mtp::VisionErrc::TooSmall);
  EXPECT_EQ(est.estimate(cv::Mat(480, 640, CV_8UC1, cv::Scalar(5))).error().code, mtp::VisionErrc::NoTarget);
  EXPECT_EQ(est.estimate(cv::Mat(480, 640, CV_8UC1, cv::Scalar(255))).error().code, mtp::VisionErrc::Saturated);
  cv::Mat noise(480, 640, CV_8UC1);
  cv::randu(noise, 0, 256);
  EXPECT_FALSE(est.estimate(noise).ok());
}
