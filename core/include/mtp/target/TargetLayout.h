#pragma once
// What the dynamic target looks like on the LCD (chapter 4, Fig 4.8 and 4.18; DESIGN.md default
// cross-hairs layout). Placement (where it is on the LCD) is separate: TargetPlacement.

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "mtp/target/OffsetCode.h"

namespace mtp {

enum class TargetPattern { Crosshair, Checker, Grid };
/// Table 4.1: white target on black background, or black on white.
enum class TargetPolarity { WhiteOnBlack, BlackOnWhite };

/// Layout of the target: pattern, polarity, reference elements and element intensities (0–255).
/// Cross-hairs: vertical line = one lit stripe column over the whole LCD height, horizontal line =
/// one lit pixel row over the whole width, dots = single lit pixels. Checker (2×2): the top-left
/// and bottom-right quadrants are lit up to the LCD edges; its reference dots (if any) are drawn
/// inverted with respect to the quadrant they fall in. Grid (docs/grid-target.md): lines every
/// kGridPeriodPixels LCD pixels in both axes — one lit stripe column every 3·kGridPeriodPixels stripes
/// and one lit pixel row every kGridPeriodPixels rows, over the whole LCD — plus an L of three filled
/// cells beside the reference intersection (the locator, at dotIntensity); no dots, no offset code.
struct TargetLayout {
  TargetPattern pattern = TargetPattern::Crosshair;
  TargetPolarity polarity = TargetPolarity::WhiteOnBlack;
  /// Reference dots, LCD pixels (dx, dy) from the intersection pixel; default dX1 = 6, dX2 = 8, dY = 7.
  std::vector<std::array<int, 2>> referenceElements{{-3, -3}, {3, -3}, {-4, 4}, {4, 4}};
  int lineIntensity = 255;      ///< lit stripe / row level
  int dotIntensity = 255;       ///< reference dot level
  int backgroundIntensity = 0;  ///< background level (before polarity inversion)
  /// Embedded offset code (chapter 6); drawn when offsetCode.enabled, cross-hairs only.
  OffsetCodeLayout offsetCode;
  bool operator==(const TargetLayout&) const = default;
};

/// Period of the grid pattern's lines, LCD pixels, in both axes.
inline constexpr int kGridPeriodPixels = 3;

/// Where the target sits on the LCD: the vertical line is absolute stripe `stripeIndex`
/// (column = stripeIndex / 3, stripe = stripeIndex % 3), the horizontal line is LCD row `rowIndex`.
/// For the checker the corner lies on the left edge of that stripe and the top edge of that row.
/// For the grid they are the reference vertical and horizontal lines (the locator's corner).
struct TargetPlacement {
  int stripeIndex = 0;
  int rowIndex = 0;
  /// Fine offset carried by the embedded code (eq. 6.3), µm, quantised by encodeOffset().
  double codeOffsetXUm = 0;
  double codeOffsetYUm = 0;
  bool operator==(const TargetPlacement&) const = default;
};

std::string toString(TargetPattern p);
/// "crosshair" / "checker" / "grid" → the pattern; std::nullopt for any other name.
std::optional<TargetPattern> targetPatternFromName(const std::string& name);
std::string toString(TargetPolarity p);

}  // namespace mtp
