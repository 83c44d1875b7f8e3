#include "mtp/target/TargetErrc.h"
#include "mtp/target/TargetRasterizer.h"

#include <gtest/gtest.h>

#include <set>
#include <utility>

using namespace mtp;

namespace {

LcdGeometry smallLcd() {
  LcdGeometry lcd;
  lcd.columns = 20;
  lcd.rows = 16;
  return lcd;
}

cv::Vec3b at(const LcdImage& img, int col, int row) { return img.rgb.at<cv::Vec3b>(row, col); }

}  // namespace

TEST(TargetRasterizer, VerticalLineIsOneStripeColumnAndHorizontalLineOneRow) {
  const LcdGeometry lcd = smallLcd();
  TargetLayout layout;
  layout.referenceElements.clear();
  const auto img = rasterizeTarget(lcd, layout, {22, 5});  // column 7, stripe 1 (G)
  ASSERT_TRUE(img.ok());
  ASSERT_EQ(img->rgb.cols, 20);
  ASSERT_EQ(img->rgb.rows, 16);
  for (int r = 0; r < lcd.rows; ++r)
    for (int c = 0; c < lcd.columns; ++c) {
      const cv::Vec3b expect = r == 5 ? cv::Vec3b(255, 255, 255) : c == 7 ? cv::Vec3b(0, 255, 0) : cv::Vec3b(0, 0, 0);
      ASSERT_EQ(at(*img, c, r), expect) << "pixel " << c << "," << r;
    }
  EXPECT_DOUBLE_EQ(img->refXUm, 22.5 * 98.0);
  EXPECT_DOUBLE_EQ(img->refYUm, 5.5 * 294.0);
}

TEST(TargetRasterizer, StripeAddressingFollowsSubpixelOrder) {
  LcdGeometry lcd = smallLcd();
  TargetLayout layout;
  layout.referenceElements.clear();
  for (int k = 0; k < 3; ++k) {
    lcd.order = SubpixelOrder::RGB;
    auto img = rasterizeTarget(lcd, layout, {3 * 4 + k, 10});
    ASSERT_TRUE(img.ok());
    EXPECT_EQ(at(*img, 4, 2)[k], 255);
    EXPECT_EQ(img->stripeLevel(4, 2, k), 255);
    EXPECT_EQ(at(*img, 4, 2)[0] + at(*img, 4, 2)[1] + at(*img, 4, 2)[2], 255);
    lcd.order = SubpixelOrder::BGR;  // physical left stripe is blue: channel 2 − k
    img = rasterizeTarget(lcd, layout, {3 * 4 + k, 10});
    EXPECT_EQ(at(*img, 4, 2)[2 - k], 255);
    EXPECT_EQ(img->stripeLevel(4, 2, k), 255);
  }
}

TEST(TargetRasterizer, ReferenceDotsAreSingleLitPixelsAtTheirOffsets) {
  const LcdGeometry lcd = smallLcd();
  TargetLayout layout;
  layout.dotIntensity = 200;
  const auto img = rasterizeTarget(lcd, layout, {3 * 9 + 2, 8});
  ASSERT_TRUE(img.ok());
  std::set<std::pair<int, int>> dots;
  for (int r = 0; r < lcd.rows; ++r)
    for (int c = 0; c < lcd.columns; ++c)
      if (at(*img, c, r) == cv::Vec3b(200, 200, 200)) dots.insert({c - 9, r - 8});
  EXPECT_EQ(dots, (std::set<std::pair<int, int>>{{-3, -3}, {3, -3}, {-4, 4}, {4, 4}}));
}

TEST(TargetRasterizer, CheckerCornerOnStripeLeftEdgeAndRowTopEdge) {
  const LcdGeometry lcd = smallLcd();
  TargetLayout layout;
  layout.pattern = TargetPattern::Checker;
  layout.referenceElements.clear();
  const auto img = rasterizeTarget(lcd, layout, {10, 4});  // column 3, stripe 1
  ASSERT_TRUE(img.ok());
  EXPECT_DOUBLE_EQ(img->refXUm, 10 * 98.0);
  EXPECT_DOUBLE_EQ(img->refYUm, 4 * 294.0);
  // Top rows: stripes 0…9 lit (pixels 0–2 full, pixel 3 only R); bottom rows: stripes ≥ 10 lit.
  EXPECT_EQ(at(*img, 2, 3), cv::Vec3b(255, 255, 255));
  EXPECT_EQ(at(*img, 3, 3), cv::Vec3b(255, 0, 0));
  EXPECT_EQ(at(*img, 4, 3), cv::Vec3b(0, 0, 0));
  EXPECT_EQ(at(*img, 2, 4), cv::Vec3b(0, 0, 0));
  EXPECT_EQ(at(*img, 3, 4), cv::Vec3b(0, 255, 255));
  EXPECT_EQ(at(*img, 19, 15), cv::Vec3b(255, 255, 255));
  EXPECT_EQ(at(*img, 0, 0), cv::Vec3b(255, 255, 255));
  EXPECT_EQ(at(*img, 19, 0), cv::Vec3b(0, 0, 0));
  EXPECT_EQ(at(*img, 0, 15), cv::Vec3b(0, 0, 0));
}

TEST(TargetRasterizer, BlackOnWhiteInvertsEveryLevel) {
  const LcdGeometry lcd = smallLcd();
  TargetLayout layout;
  const auto white = rasterizeTarget(lcd, layout, {22, 5});
  layout.polarity = TargetPolarity::BlackOnWhite;
  const auto black = rasterizeTarget(lcd, layout, {22, 5});
  ASSERT_TRUE(white.ok() && black.ok());
  cv::Mat sum;
  cv::add(white->rgb, black->rgb, sum);
  EXPECT_EQ(cv::countNonZero(sum.reshape(1) != 255), 0);
  EXPECT_EQ(at(*black, 7, 0), cv::Vec3b(255, 0, 255));
}

TEST(TargetRasterizer, RejectsPlacementOutsideTheLcd) {
  const LcdGeometry lcd = smallLcd();
  EXPECT_EQ(rasterizeTarget(lcd, {}, {60, 0}).error().code, TargetErrc::PlacementOutOfLcd);
  EXPECT_EQ(rasterizeTarget(lcd, {}, {0, 16}).error().code, TargetErrc::PlacementOutOfLcd);
  EXPECT_EQ(rasterizeTarget(lcd, {}, {-1, 3}).error().code, TargetErrc::PlacementOutOfLcd);
  TargetLayout bad;
  bad.lineIntensity = 300;
  EXPECT_EQ(rasterizeTarget(lcd, bad, {10, 3}).error().code, TargetErrc::BadIntensity);
}

TEST(TargetRasterizer, DrawsTheOffsetCodeCellsWhenEnabled) {
  LcdGeometry lcd = smallLcd();
  lcd.columns = 40;
  lcd.rows = 40;
  TargetLayout layout;
  layout.offsetCode.enabled = true;
  layout.offsetCode.intensity = 180;
  const TargetPlacement place{3 * 20 + 1, 20, 45.0, 120.0};
  const auto img = rasterizeTarget(lcd, layout, place);
  ASSERT_TRUE(img.ok());
  const auto word = encodeOffset(45.0, 120.0, lcd, layout.offsetCode);
  ASSERT_TRUE(word.ok());
  int litCells = 0;
  for (const OffsetCodeCell& c : offsetCodeCells(*word, layout.offsetCode)) {
    const int col = 20 + c.dx, row = 20 + c.dy;
    for (int k = 0; k < 3; ++k) {
      if (c.stripe >= 0 && c.stripe != k) continue;
      EXPECT_EQ(img->stripeLevel(col, row, k), c.lit ? 180 : 0) << "cell " << c.dx << "," << c.dy << " k " << k;
    }
    litCells += c.lit;
  }
  EXPECT_GT(litCells, 10);
  layout.offsetCode.enabled = true;
  EXPECT_EQ(rasterizeTarget(lcd, layout, {61, 20, 200.0, 0.0}).error().code, TargetErrc::OffsetOutOfRange);
}

// docs/grid-target.md's rule, stripe by stripe: lines at s ≡ s0 (mod 9) and r ≡ r0 (mod 3), the
// locator's cells (0, 0), (1, 0), (0, 1) filled between their lines at dot_intensity.
TEST(TargetRasterizer, GridLitStripesFollowTheDocumentedRule) {
  LcdGeometry lcd = smallLcd();
  lcd.columns = 24;
  lcd.rows = 18;
  TargetLayout layout;
  layout.pattern = TargetPattern::Grid;
  layout.lineIntensity = 200;
  layout.dotIntensity = 150;
  layout.backgroundIntensity = 10;
  const int s0 = 22, r0 = 7;  // column 7, green stripe
  const auto img = rasterizeTarget(lcd, layout, {s0, r0});
  ASSERT_TRUE(img.ok());
  auto locator = [&](int s, int r) {
    for (const auto& [i, j] : {std::pair{0, 0}, {1, 0}, {0, 1}})
      if (s > s0 + 9 * i && s < s0 + 9 * (i + 1) && r > r0 + 3 * j && r < r0 + 3 * (j + 1)) return true;
    return false;
  };
  int lit = 0, loc = 0;
  for (int r = 0; r < lcd.rows; ++r)
    for (int s = 0; s < 3 * lcd.columns; ++s) {
      const bool line = (s - s0) % 9 == 0 || (r - r0) % 3 == 0;
      const int expect = line ? 200 : locator(s, r) ? 150 : 10;
      lit += line, loc += expect == 150;
      ASSERT_EQ(img->stripeLevel(s / 3, r, s % 3), expect) << "stripe " << s << " row " << r;
    }
  EXPECT_EQ(loc, 3 * 8 * 2);
  EXPECT_GT(lit, 0);
  EXPECT_DOUBLE_EQ(img->refXUm, 22.5 * 98.0);
  EXPECT_DOUBLE_EQ(img->refYUm, 7.5 * 294.0);
  EXPECT_EQ(targetPatternFromName("grid"), TargetPattern::Grid);
  EXPECT_EQ(toString(TargetPattern::Grid), "grid");
  EXPECT_FALSE(targetPatternFromName("Grid").has_value());
}
