// libFuzzer target: arbitrary 8-bit frames. The first 4 bytes choose the frame size (32…320 ×
// 32…240), the method and options; the rest is tiled as pixel data. Contract: every frame gives an
// estimate or an error result; no crash, hang, NaN in an ok result.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <opencv2/core.hpp>

#include "mtp/vision/CheckerEstimator.h"
#include "mtp/vision/CrosshairEstimator.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 5) return 0;
  const int w = 32 + data[0] % 289, h = 32 + data[1] % 209;
  const uint8_t flags = data[2];
  mtp::EstimatorConfig cfg;
  cfg.camera.width = w;
  cfg.camera.height = h;
  cfg.options.dissertationMethod = flags & 1;
  cfg.options.measureDots = flags & 2;
  cfg.options.trackRoi = flags & 4;
  if (flags & 8) cfg.layout.polarity = mtp::TargetPolarity::BlackOnWhite;
  cfg.options.matchedProfile = flags & 32;
  cfg.camera.invMagnification = 7.6641 * (0.5 + data[3] / 255.0);
  cv::Mat frame(h, w, CV_8UC1);
  const size_t n = size - 4;
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) frame.at<uint8_t>(v, u) = data[4 + (static_cast<size_t>(v) * w + u) % n];
  mtp::EstimateOverlay overlay;
  auto check = [](const mtp::Result<mtp::PoseEstimate>& r) {
    if (r.ok() && !(std::isfinite(r->xPx) && std::isfinite(r->yPx) && std::isfinite(r->thetaRad))) std::abort();
  };
  if (flags & 16) {
    mtp::CheckerEstimator est(cfg);
    check(est.estimate(frame, &overlay));
  } else {
    mtp::CrosshairEstimator est(cfg);
    check(est.estimate(frame, &overlay));
    check(est.estimate(frame, &overlay));  // second frame exercises ROI tracking
  }
  return 0;
}
