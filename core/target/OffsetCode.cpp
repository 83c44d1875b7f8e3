#include "mtp/target/OffsetCode.h"
#include "mtp/target/TargetErrc.h"

#include <cmath>
#include <string>

namespace mtp {
namespace {

int maxCode(double pitchUm, double stepUm, int wordBits) {
  if (stepUm <= 0 || wordBits <= 0 || wordBits > 30) return -1;
  const int byRange = static_cast<int>(std::floor((pitchUm - stepUm) / stepUm + 1e-9));
  return std::min(byRange, (1 << wordBits) - 1);
}

std::vector<bool> toBits(int code, int wordBits) {
  std::vector<bool> bits;
  bool parity = false;
  for (int i = wordBits - 1; i >= 0; --i) {
    const bool b = ((code >> i) & 1) != 0;
    bits.push_back(b);
    parity = parity != b;
  }
  bits.push_back(parity);
  return bits;
}

Result<int> fromBits(const std::vector<bool>& bits, int wordBits, const char* axis) {
  if (static_cast<int>(bits.size()) != wordBits + 1)
    return Result<int>::fail(TargetErrc::BadBitCount, std::string(axis) + " code: expected " +
                                                          std::to_string(wordBits + 1) + " bits (word + parity), got " +
                                                          std::to_string(bits.size()));
  int code = 0;
  bool parity = false;
  for (int i = 0; i < wordBits; ++i) {
    code = (code << 1) | (bits[i] ? 1 : 0);
    parity = parity != bits[i];
  }
  if (parity != bits[wordBits])
    return Result<int>::fail(axis[0] == 'X' ? TargetErrc::ParityErrorX : TargetErrc::ParityErrorY,
                             std::string(axis) + " code: parity bit does not match the word bits");
  return code;
}

}  // namespace

int maxOffsetCodeX(const LcdGeometry& lcd, const OffsetCodeLayout& layout) {
  return maxCode(lcd.stripePitchUm(), layout.stepUm, layout.xWordBits);
}

int maxOffsetCodeY(const LcdGeometry& lcd, const OffsetCodeLayout& layout) {
  return maxCode(lcd.pitchVUm, layout.stepUm, layout.yWordBits);
}

Result<OffsetCodeWord> encodeOffset(double xUm, double yUm, const LcdGeometry& lcd, const OffsetCodeLayout& layout) {
  const int maxX = maxOffsetCodeX(lcd, layout), maxY = maxOffsetCodeY(lcd, layout);
  if (!std::isfinite(xUm) || !std::isfinite(yUm) || maxX < 0 || maxY < 0)
    return Result<OffsetCodeWord>::fail(TargetErrc::OffsetOutOfRange, "offset or code layout is not usable");
  const long xc = std::lround(xUm / layout.stepUm), yc = std::lround(yUm / layout.stepUm);
  if (xc < 0 || xc > maxX)
    return Result<OffsetCodeWord>::fail(
        TargetErrc::OffsetOutOfRange,
        "X offset " + std::to_string(xUm) + " µm outside [0, " + std::to_string(maxX * layout.stepUm) + "] µm");
  if (yc < 0 || yc > maxY)
    return Result<OffsetCodeWord>::fail(
        TargetErrc::OffsetOutOfRange,
        "Y offset " + std::to_string(yUm) + " µm outside [0, " + std::to_string(maxY * layout.stepUm) + "] µm");
  OffsetCodeWord w;
  w.xCode = static_cast<int>(xc);
  w.yCode = static_cast<int>(yc);
  w.xUm = w.xCode * layout.stepUm;
  w.yUm = w.yCode * layout.stepUm;
  w.bits.x = toBits(w.xCode, layout.xWordBits);
  w.bits.y = toBits(w.yCode, layout.yWordBits);
  return w;
}

Result<OffsetCodeWord> decodeOffsetBits(const OffsetCodeBits& bits, const LcdGeometry& lcd,
                                        const OffsetCodeLayout& layout) {
  const Result<int> xc = fromBits(bits.x, layout.xWordBits, "X");
  if (!xc) return xc.error();
  const Result<int> yc = fromBits(bits.y, layout.yWordBits, "Y");
  if (!yc) return yc.error();
  if (*xc > maxOffsetCodeX(lcd, layout) || *yc > maxOffsetCodeY(lcd, layout))
    return Result<OffsetCodeWord>::fail(TargetErrc::OffsetOutOfRange, "decoded code exceeds the range of Table 6.1");
  OffsetCodeWord w;
  w.xCode = *xc;
  w.yCode = *yc;
  w.xUm = w.xCode * layout.stepUm;
  w.yUm = w.yCode * layout.stepUm;
  w.bits = bits;
  return w;
}

std::array<bool, 3> offsetSymbolElements(bool bit) {
  return bit ? std::array<bool, 3>{true, false, true} : std::array<bool, 3>{false, true, false};
}

Result<bool> decodeOffsetSymbol(const std::array<bool, 3>& e) {
  if (e == offsetSymbolElements(true)) return true;
  if (e == offsetSymbolElements(false)) return false;
  return Result<bool>::fail(TargetErrc::InvalidSymbol, "elements are neither (1,0,1) nor (0,1,0)");
}

std::vector<OffsetCodeCell> offsetCodeCells(const OffsetCodeWord& word, const OffsetCodeLayout& layout) {
  std::vector<OffsetCodeCell> cells;
  using A = OffsetCodeAxis;
  using R = OffsetCodeRole;
  // X start: 5 whole pixels in one column, centred on the band row.
  for (int e = 0; e < 5; ++e)
    cells.push_back({A::X, R::Start, 0, e, layout.xStartDx, layout.xStartDy - 2 + e, -1, true});
  // Y start: 5 stripes in one row, centred on the code column (absolute stripe 3·c − 1 … 3·c + 3).
  for (int e = 0; e < 5; ++e) {
    const int s = 3 * layout.yStartDx - 1 + e;  // stripe index relative to the intersection pixel's left stripe
    const int col = s >= 0 ? s / 3 : -((-s + 2) / 3);
    cells.push_back({A::Y, R::Start, 0, e, col, layout.yStartDy, s - 3 * col, true});
  }
  const int nx = static_cast<int>(word.bits.x.size());
  for (int i = 0; i < nx; ++i) {
    const auto el = offsetSymbolElements(word.bits.x[i]);
    for (int e = 0; e < 3; ++e)
      cells.push_back(
          {A::X, i + 1 == nx ? R::Parity : R::Word, i, e, layout.xStartDx + 1 + i, layout.xStartDy - 1 + e, -1, el[e]});
  }
  const int ny = static_cast<int>(word.bits.y.size());
  for (int j = 0; j < ny; ++j) {
    const auto el = offsetSymbolElements(word.bits.y[j]);
    for (int e = 0; e < 3; ++e)
      cells.push_back(
          {A::Y, j + 1 == ny ? R::Parity : R::Word, j, e, layout.yStartDx, layout.yStartDy + 1 + j, e, el[e]});
  }
  return cells;
}

}  // namespace mtp
