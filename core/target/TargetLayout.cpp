#include "mtp/target/TargetLayout.h"

#include "mtp/target/LcdGeometry.h"

namespace mtp {

std::string toString(SubpixelOrder o) { return o == SubpixelOrder::RGB ? "RGB" : "BGR"; }
std::string toString(TargetPattern p) { return p == TargetPattern::Crosshair ? "crosshair" : "checker"; }
std::string toString(TargetPolarity p) {
  return p == TargetPolarity::WhiteOnBlack ? "white_on_black" : "black_on_white";
}

}  // namespace mtp
