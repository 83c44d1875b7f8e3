#pragma once
// Synthetic monochrome camera: renders an LCD raster (LcdImage) through the camera model of
// eq. 4.7 (CameraModel.h, DESIGN.md conventions) into a W×H 8-bit frame, with area integration of
// the stripe apertures and black matrix, Gaussian optics blur, R/G/B response, vignetting, PRNU,
// LCD mura, black level, read and shot noise and saturation (RenderSettings). Also returns the
// ground truth: the target's reference point in the image and θ.
//
// Area integration: each CCD pixel's footprint is sampled on a regular S×S grid; each sample is
// the emission of the stripe cell under it, box-filtered over the sample's own size (linear ramps
// at the aperture edges, width min(sample size, black-matrix gap)), so a line's rendered position
// varies continuously with its true position instead of in 1/S-pixel steps. The blur is applied
// on a grid K = RenderSettings::blurGrid times finer than the pixels (default 1), before the pixel
// integration (K×K binning), as in the optics; this keeps the pixel-phase bias of a narrow line's
// centroid small (see blurGrid for numbers).
// Speed: only pixels near lit cells are integrated when the visible target is sparse (the dark
// background is one constant level before noise); dense targets (checker, black-on-white) integrate
// every pixel. Thread: one instance per thread (render() reuses internal buffers).

#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "mtp/base/Result.h"
#include "mtp/optics/CameraModel.h"
#include "mtp/optics/RenderSettings.h"
#include "mtp/target/LcdImage.h"
#include "mtp/target/TargetLayout.h"

namespace mtp {

/// One rendered frame and its ground truth (DESIGN.md conventions).
struct RenderedFrame {
  cv::Mat gray;        ///< CV_8UC1, camera height × width
  cv::Mat expectedDn;  ///< CV_32F noiseless, unclipped expected level; empty unless keepExpected
  CameraPose pose;     ///< extrinsics used
  double xPx = 0;      ///< reference point (line centre lines' intersection / checker corner), px
  double yPx = 0;
  double thetaRad = 0;  ///< angle of the LCD +X axis in the image, (−π, π]
};

/// What `mtp render` draws: a target placed on the LCD and seen at image centre + offset with θ.
struct TargetShot {
  TargetLayout layout;
  TargetPlacement placement;
  double thetaRad = 0;   ///< θ of the LCD +X axis in the image
  double offsetUPx = 0;  ///< reference point lands at principal point + (offsetU, offsetV), px
  double offsetVPx = 0;
  bool operator==(const TargetShot&) const = default;
};

/// Renders camera frames of an LCD raster (see the file comment).
class SyntheticCamera {
 public:
  explicit SyntheticCamera(const CameraModel& camera, const RenderSettings& settings = {});

  const CameraModel& camera() const { return camera_; }
  const RenderSettings& settings() const { return settings_; }
  /// Changes the photometry (recomputes the vignetting × PRNU gain map).
  void setSettings(const RenderSettings& settings);
  /// Changes the camera (size, pixel, magnification, mirror).
  void setCamera(const CameraModel& camera);

  /// Renders `lcd` seen with extrinsics `pose`; `seed` seeds the temporal noise (same seed and
  /// inputs → identical frame). Errors: OpticsErrc::BadRenderSettings, OpticsErrc::BadLcdImage.
  Result<RenderedFrame> render(const LcdImage& lcd, const CameraPose& pose, std::uint64_t seed);
  /// Rasterises `shot` on `lcd` (cached while unchanged) and renders it at shotPose().
  Result<RenderedFrame> renderShot(const LcdGeometry& lcd, const TargetShot& shot, std::uint64_t seed);

  /// The pose that puts the shot's reference point at principal point + offset with θ.
  static CameraPose shotPose(const CameraModel& camera, const LcdGeometry& lcd, const TargetShot& shot);

 private:
  void rebuildGainMap();

  CameraModel camera_;
  RenderSettings settings_;
  cv::Mat gainMap_;           // CV_32F: gain · vignetting · PRNU per pixel
  cv::Mat fine_;              // CV_32F scratch: emission integrated on the K× finer grid
  cv::Mat emission_;          // CV_32F scratch: integrated emission E per pixel
  cv::Mat noise_;             // CV_32F scratch: standard normal samples
  cv::Mat mask_;              // CV_8U scratch: pixels to integrate
  std::vector<float> table_;  // per-frame stripe emission of the visible LCD window
  bool cacheValid_ = false;
  LcdGeometry cachedLcd_;
  TargetShot cachedShot_;
  LcdImage cachedImage_;
};

}  // namespace mtp
