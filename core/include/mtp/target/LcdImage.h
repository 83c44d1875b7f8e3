#pragma once
// The LCD raster the target window paints 1:1: one RGB triple per LCD pixel.

#include <opencv2/core.hpp>

#include "mtp/target/LcdGeometry.h"

namespace mtp {

/// An LCD frame: `rgb` is CV_8UC3, rows × columns of the LCD, channels in R, G, B order (as
/// QImage::Format_RGB888 paints it; NOT OpenCV's usual BGR). With SubpixelOrder::RGB channel c lights
/// physical stripe c, with BGR it lights stripe 2 − c. `refXUm`/`refYUm` is the target's reference
/// point (cross-hairs intersection of the line centre lines, checker corner), LCD µm.
struct LcdImage {
  cv::Mat rgb;
  LcdGeometry lcd;
  double refXUm = 0;
  double refYUm = 0;

  /// Level 0–255 of physical stripe k (0 left … 2 right) of LCD pixel (col, row).
  int stripeLevel(int col, int row, int k) const {
    const int c = lcd.order == SubpixelOrder::RGB ? k : 2 - k;
    return rgb.ptr<cv::Vec3b>(row)[col][c];
  }
};

}  // namespace mtp
