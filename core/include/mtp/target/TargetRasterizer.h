#pragma once
// Rasterises a target (layout + placement) to the LCD RGB image, pixel-exact (Fig 4.8, Fig 6.4).

#include <Eigen/Core>

#include "mtp/base/Result.h"
#include "mtp/target/LcdImage.h"
#include "mtp/target/TargetLayout.h"

namespace mtp {

/// The target's reference point, LCD µm: cross-hairs and grid = centre of stripe `stripeIndex` ×
/// centre of row `rowIndex`; checker = left edge of that stripe × top edge of that row.
Eigen::Vector2d targetReferenceUm(const LcdGeometry& lcd, TargetPattern pattern, const TargetPlacement& placement);

/// Draws the target on a full LCD raster (lcd.columns × lcd.rows). Errors: TargetErrc::PlacementOutOfLcd,
/// TargetErrc::BadIntensity, TargetErrc::OffsetOutOfRange (offset code enabled with an offset it cannot carry).
/// Element levels: background = layout.backgroundIntensity, lines / dots / code at their
/// intensities (the grid's locator at dotIntensity); BlackOnWhite inverts every level (v → 255 − v). Thread-safe,
/// allocates the raster.
Result<LcdImage> rasterizeTarget(const LcdGeometry& lcd, const TargetLayout& layout, const TargetPlacement& placement);

}  // namespace mtp
