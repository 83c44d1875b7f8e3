#pragma once
// The frame checks every estimator shares (FrameInput): empty, 16-bit without conversion, too small,
// blank, saturated and pure-noise frames come back with their error codes.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>

template <typename Estimator>
void expectCommonBadFramesRefused(Estimator& est) {
  EXPECT_EQ(est.estimate(cv::Mat()).error().code, "bad_format");
  EXPECT_EQ(est.estimate(cv::Mat(480, 640, CV_16UC1, cv::Scalar(0))).error().code, "bad_format");
  EXPECT_EQ(est.estimate(cv::Mat(16, 16, CV_8UC1, cv::Scalar(0))).error().code, "too_small");
  EXPECT_EQ(est.estimate(cv::Mat(480, 640, CV_8UC1, cv::Scalar(5))).error().code, "no_target");
  EXPECT_EQ(est.estimate(cv::Mat(480, 640, CV_8UC1, cv::Scalar(255))).error().code, "saturated");
  cv::Mat noise(480, 640, CV_8UC1);
  cv::randu(noise, 0, 256);
  EXPECT_FALSE(est.estimate(noise).ok());
}
