#pragma once
// The vision thread's latest camera frame as published for a viewer (the GUI's camera dock): the
// image the estimator saw, its intermediate results and the measurement handed to the loop.
// Published by RunSession at a throttled rate (RunSession::setLiveFrameRateHz); immutable once
// published (shared by const pointer, the image is never written again).

#include <cstdint>
#include <opencv2/core.hpp>
#include <string>

#include "mtp/geometry/Pose2.h"
#include "mtp/runtime/FrameSample.h"
#include "mtp/vision/EstimateOverlay.h"
#include "mtp/vision/PoseEstimate.h"

namespace mtp {

/// One published frame of the vision role.
struct LiveFrame {
  cv::Mat gray;                ///< 8-bit frame as estimated (empty when the capture failed)
  bool estimated = false;      ///< the estimator succeeded: `estimate` and `overlay` are set
  PoseEstimate estimate;       ///< image px / LCD µm / rad (PoseEstimate conventions)
  EstimateOverlay overlay;     ///< transition points, fitted lines, intersection, dots (px)
  FrameSample sample;          ///< the measurement x̄ delivered to the loop (readyNs not set)
  Pose2 truth;                 ///< simulated true stage pose at exposure (hardware camera: zero)
  std::uint64_t jobIndex = 0;  ///< frame job index (increases with every frame the loop asked for)
  std::uint64_t sequence = 0;  ///< increases with every publication (1 = first)
  std::string source;          ///< camera description ("synthetic camera", "VideoCapture 0", …)
  std::string error;           ///< why there is no frame / no estimate ("" when estimated)
};

}  // namespace mtp
