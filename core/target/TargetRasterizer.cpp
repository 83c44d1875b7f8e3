#include "mtp/target/TargetRasterizer.h"
#include "mtp/target/TargetErrc.h"

#include <array>
#include <string>

namespace mtp {
namespace {

bool validLevel(int v) { return v >= 0 && v <= 255; }

/// Sets physical stripe k of pixel (col, row) to `level`; cells outside the LCD are skipped.
void setStripe(cv::Mat& rgb, const LcdGeometry& lcd, int col, int row, int k, int level) {
  if (col < 0 || row < 0 || col >= rgb.cols || row >= rgb.rows) return;
  const int c = lcd.order == SubpixelOrder::RGB ? k : 2 - k;
  rgb.ptr<cv::Vec3b>(row)[col][c] = static_cast<uchar>(level);
}

void setPixel(cv::Mat& rgb, int col, int row, int level) {
  if (col < 0 || row < 0 || col >= rgb.cols || row >= rgb.rows) return;
  const auto l = static_cast<uchar>(level);
  rgb.ptr<cv::Vec3b>(row)[col] = cv::Vec3b(l, l, l);
}

/// The grid of docs/grid-target.md: with s0 = stripeIndex, r0 = rowIndex and N = kGridPeriodPixels,
/// stripe s of every row is lit when s ≡ s0 (mod 3N) (vertical lines), every stripe of row r when
/// r ≡ r0 (mod N) (horizontal lines); the locator fills the cells (i, j) = (0, 0), (1, 0), (0, 1):
/// the stripes s0 + 3N·i < s < s0 + 3N·(i + 1) of the rows r0 + N·j + 1 … r0 + N·j + N − 1.
void drawGrid(cv::Mat& img, const LcdGeometry& lcd, const TargetPlacement& p, int line, int locator) {
  constexpr int N = kGridPeriodPixels, NS = 3 * kGridPeriodPixels;
  const int nStripes = 3 * lcd.columns;
  const int s0 = p.stripeIndex % NS, r0 = p.rowIndex % N;
  for (int r = 0; r < lcd.rows; ++r) {
    if (r % N == r0) {
      img.row(r).setTo(cv::Scalar::all(line));
      continue;
    }
    for (int s = s0; s < nStripes; s += NS) setStripe(img, lcd, s / 3, r, s % 3, line);
  }
  for (const auto& [i, j] : {std::array<int, 2>{0, 0}, {1, 0}, {0, 1}})
    for (int r = p.rowIndex + N * j + 1; r < p.rowIndex + N * (j + 1); ++r)
      for (int s = p.stripeIndex + NS * i + 1; s < p.stripeIndex + NS * (i + 1); ++s)
        if (s < nStripes) setStripe(img, lcd, s / 3, r, s % 3, locator);
}

}  // namespace

Eigen::Vector2d targetReferenceUm(const LcdGeometry& lcd, TargetPattern pattern, const TargetPlacement& p) {
  if (pattern == TargetPattern::Checker) return {lcd.stripeLeftXUm(p.stripeIndex), lcd.rowTopYUm(p.rowIndex)};
  return {lcd.stripeCenterXUm(p.stripeIndex), lcd.rowCenterYUm(p.rowIndex)};
}

Result<LcdImage> rasterizeTarget(const LcdGeometry& lcd, const TargetLayout& layout, const TargetPlacement& p) {
  if (lcd.columns <= 0 || lcd.rows <= 0 || lcd.columns > 20000 || lcd.rows > 20000)
    return Result<LcdImage>::fail(TargetErrc::BadLcd, "LCD resolution must be 1…20000 pixels per axis");
  if (p.stripeIndex < 0 || p.stripeIndex >= 3 * lcd.columns || p.rowIndex < 0 || p.rowIndex >= lcd.rows)
    return Result<LcdImage>::fail(TargetErrc::PlacementOutOfLcd, "stripe_index " + std::to_string(p.stripeIndex) +
                                                                     " / row_index " + std::to_string(p.rowIndex) +
                                                                     " outside the " + std::to_string(lcd.columns) +
                                                                     "×" + std::to_string(lcd.rows) + " LCD");
  if (!validLevel(layout.lineIntensity) || !validLevel(layout.dotIntensity) ||
      !validLevel(layout.backgroundIntensity) || !validLevel(layout.offsetCode.intensity))
    return Result<LcdImage>::fail(TargetErrc::BadIntensity, "element intensities must be 0…255");

  LcdImage out;
  out.lcd = lcd;
  const Eigen::Vector2d ref = targetReferenceUm(lcd, layout.pattern, p);
  out.refXUm = ref.x();
  out.refYUm = ref.y();
  const int bg = layout.backgroundIntensity;
  out.rgb = cv::Mat(lcd.rows, lcd.columns, CV_8UC3, cv::Scalar(bg, bg, bg));
  cv::Mat& img = out.rgb;
  const int col0 = p.stripeIndex / 3, k0 = p.stripeIndex % 3, row0 = p.rowIndex;

  if (layout.pattern == TargetPattern::Crosshair) {
    for (int r = 0; r < lcd.rows; ++r) setStripe(img, lcd, col0, r, k0, layout.lineIntensity);
    img.row(row0).setTo(cv::Scalar::all(layout.lineIntensity));
    for (const auto& d : layout.referenceElements) setPixel(img, col0 + d[0], row0 + d[1], layout.dotIntensity);
    if (layout.offsetCode.enabled) {
      const Result<OffsetCodeWord> word = encodeOffset(p.codeOffsetXUm, p.codeOffsetYUm, lcd, layout.offsetCode);
      if (!word) return word.error();
      for (const OffsetCodeCell& c : offsetCodeCells(*word, layout.offsetCode)) {
        if (!c.lit) continue;
        if (c.stripe < 0)
          setPixel(img, col0 + c.dx, row0 + c.dy, layout.offsetCode.intensity);
        else
          setStripe(img, lcd, col0 + c.dx, row0 + c.dy, c.stripe, layout.offsetCode.intensity);
      }
    }
  } else if (layout.pattern == TargetPattern::Grid) {
    drawGrid(img, lcd, p, layout.lineIntensity, layout.dotIntensity);
  } else {
    const int lit = layout.lineIntensity;
    // Stripe-exact quadrants: stripes < stripeIndex above row0, stripes ≥ stripeIndex from row0 on.
    for (int r = 0; r < lcd.rows; ++r) {
      const bool top = r < row0;
      for (int s = top ? 0 : p.stripeIndex; s < (top ? p.stripeIndex : 3 * lcd.columns); ++s)
        setStripe(img, lcd, s / 3, r, s % 3, lit);
    }
    for (const auto& d : layout.referenceElements) {
      const int c = col0 + d[0], r = row0 + d[1];
      if (c < 0 || r < 0 || c >= lcd.columns || r >= lcd.rows) continue;
      const bool inLit = (r < row0) == (3 * c + 1 < p.stripeIndex);
      setPixel(img, c, r, inLit ? bg : layout.dotIntensity);
    }
  }
  if (layout.polarity == TargetPolarity::BlackOnWhite) cv::bitwise_not(img, img);
  return out;
}

}  // namespace mtp
