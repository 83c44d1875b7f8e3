// libFuzzer target: arbitrary bytes decoded as an image by decodeGray8 (the formats it accepts), and
// given to both estimators. Contract: an error result or an estimate, never a crash,
// a hang or unbounded memory (decoded frames beyond 4 Mpx are skipped to keep the fuzzer fast).
#include <cstddef>
#include <cstdint>
#include <span>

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
  // The product's decode path (signature allow-list, then OpenCV); frames beyond 4 Mpx are skipped.
  auto gray = mtp::decodeGray8(std::span<const unsigned char>(data, size), "fuzz input");
  if (!gray.ok() || gray->total() > 4'000'000) return 0;
  mtp::EstimateOverlay overlay;
  (void)crosshair.estimate(*gray, &overlay);
  (void)checker.estimate(*gray, &overlay);
  return 0;
}
