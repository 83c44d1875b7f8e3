#include "mtp/target/TargetLayout.h"

#include "mtp/target/LcdGeometry.h"

namespace mtp {

std::string toString(SubpixelOrder o) { return o == SubpixelOrder::RGB ? "RGB" : "BGR"; }
std::string toString(TargetPattern p) {
  switch (p) {
    case TargetPattern::Checker:
      return "checker";
    case TargetPattern::Grid:
      return "grid";
    case TargetPattern::Crosshair:
      break;
  }
  return "crosshair";
}
std::optional<TargetPattern> targetPatternFromName(const std::string& name) {
  for (TargetPattern p : {TargetPattern::Crosshair, TargetPattern::Checker, TargetPattern::Grid})
    if (toString(p) == name) return p;
  return std::nullopt;
}
std::string toString(TargetPolarity p) {
  return p == TargetPolarity::WhiteOnBlack ? "white_on_black" : "black_on_white";
}

}  // namespace mtp
