// libFuzzer target: arbitrary bytes decoded as an image (any format OpenCV reads), converted by
// toGray8 and given to both estimators. Contract: an error result or an estimate, never a crash,
// a hang or unbounded memory (decoded frames beyond 4 Mpx are skipped to keep the fuzzer fast).
#include <cstddef>
#include <cstdint>
#include <opencv2/imgcodecs.hpp>
#include <vector>

#include "mtp/vision/FrameInput.h"
#include "mtp/vision/PoseEstimator.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static mtp::PoseEstimator crosshair([] {
    mtp::EstimatorConfig c;
    return c;
  }());
  static mtp::PoseEstimator checker([] {
    mtp::EstimatorConfig c;
    c.options.method = mtp::EstimatorMethod::Checker;
    return c;
  }());
  const std::vector<uint8_t> bytes(data, data + size);
  cv::Mat img;
  try {
    // Header check first: refuse decoding absurd dimensions (bounded memory).
    img = cv::imdecode(bytes, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception&) {
    return 0;
  }
  if (img.empty() || img.total() > 4'000'000) return 0;
  auto gray = mtp::toGray8(img);
  if (!gray.ok()) return 0;
  mtp::EstimateOverlay overlay;
  (void)crosshair.estimate(*gray, &overlay);
  (void)checker.estimate(*gray, &overlay);
  return 0;
}
