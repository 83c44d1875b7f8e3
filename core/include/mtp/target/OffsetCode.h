#pragma once
// Embedded digital offset code (chapter 6 "Embedded Digital Coding Protocol", Fig 6.4/6.5,
// Table 6.1): a binary code drawn next to the cross-hairs intersection that carries the fine
// offset x_offset of eq. 6.3, smaller than the LCD's addressable step (1/3 pixel along X, one
// pixel along Y). Encode side and pure bit decoding; sampling camera frames is the vision reader's.
//
// Layout reconstructed from the text (all positions relative to the intersection pixel
// (c0, r0) = (stripeIndex div 3, rowIndex), in whole LCD pixels, +dx right, +dy down):
//
//  Elements and symbols (Fig 6.5). A logical bit is a *symbol* of 3 elements, never all alike:
//      bit 1 = (lit, dark, lit),  bit 0 = (dark, lit, dark)   (complementary: read differentially).
//  The start marker is 5 lit elements in a row, wider than any symbol, placed just before the
//  first symbol. Each code is: start, word bits MSB first, one even-parity bit (the XOR of the
//  word bits, so word + parity hold an even number of ones).
//
//  X code (fine offset along LCD X, 5 word bits): an element is one whole LCD pixel. Symbols are
//  columns of 3 pixels read column-wise (top to bottom), proceeding left to right:
//      start   column c0+xStartDx, rows r0+xStartDy-2 … r0+xStartDy+2 (5 pixels, all lit)
//      bit i   column c0+xStartDx+1+i, rows r0+xStartDy-1, r0+xStartDy, r0+xStartDy+1
//              (i = 0 … xWordBits-1 word bits MSB first, i = xWordBits parity)
//  Y code (fine offset along LCD Y, 7 word bits): an element is one RGB stripe. Symbols are the 3
//  stripes (left to right) of one pixel read row-wise, proceeding top to bottom:
//      start   row r0+yStartDy, the 5 stripes centred on column c0+yStartDx (right stripe of
//              column c0+yStartDx-1, all 3 of c0+yStartDx, left stripe of c0+yStartDx+1)
//      bit j   pixel (c0+yStartDx, r0+yStartDy+1+j), stripes 0, 1, 2 (physical left to right)
//              (j = 0 … yWordBits-1 word bits MSB first, j = yWordBits parity)
//  Defaults (xStartDx, xStartDy) = (4, -7): X code in columns 4…10, rows -9…-5 (top right, clear of
//  the vertical line, the horizontal line and the dots at (±3, -3); at 2 the start marker sat close
//  enough to the vertical line to pull the cross-hairs estimate by up to ≈ 14 µm in rendered
//  frames, at 4 the largest frame error is 1.7 µm); (yStartDx, yStartDy) = (-7, 2):
//  Y code in columns -8…-6, rows 2…10 (bottom left, clear of the dot at (-4, 4)).
//
//  Quantisation (Table 6.1): code n stands for an offset of n·stepUm, stepUm = 3 µm (Table 6.1
//  divides the range by 3: Int(95.5/3) = 32 codes → 5 bits, Int(291.5/3) = 98 codes → 7 bits).
//  Valid codes: 0 … floor((stripe pitch − step)/step) along X (31 for 98 µm stripes), 0 … floor((V −
//  step)/step) along Y (97 for 294 µm rows), and never more than the word bits hold.

#include <array>
#include <vector>

#include "mtp/base/Result.h"
#include "mtp/target/LcdGeometry.h"

namespace mtp {

/// Where and how the offset code is drawn (see the header comment for the cell layout).
struct OffsetCodeLayout {
  bool enabled = false;  ///< draw the code with the target
  int xStartDx = 4;      ///< X code start column, LCD pixels from the intersection pixel
  int xStartDy = -7;     ///< X code centre row
  int yStartDx = -7;     ///< Y code column
  int yStartDy = 2;      ///< Y code start row
  int xWordBits = 5;     ///< Table 6.1
  int yWordBits = 7;     ///< Table 6.1
  double stepUm = 3.0;   ///< offset per code unit, µm (Table 6.1)
  int intensity = 255;   ///< level of lit code elements (0–255, before polarity)
  bool operator==(const OffsetCodeLayout&) const = default;
};

/// Which code a cell belongs to.
enum class OffsetCodeAxis { X, Y };
/// Start marker, word bit or parity bit.
enum class OffsetCodeRole { Start, Word, Parity };

/// One element of the drawn code: an LCD pixel (stripe = -1) or one stripe of it, relative to the
/// intersection pixel.
struct OffsetCodeCell {
  OffsetCodeAxis axis = OffsetCodeAxis::X;
  OffsetCodeRole role = OffsetCodeRole::Start;
  int bit = 0;      ///< symbol index (0 = MSB … wordBits = parity); 0 for the start marker
  int element = 0;  ///< element within the symbol (0…2) or start marker (0…4)
  int dx = 0;       ///< LCD pixels from the intersection pixel
  int dy = 0;
  int stripe = -1;  ///< -1 whole pixel, else physical stripe 0 (left) … 2 (right)
  bool lit = false;
  bool operator==(const OffsetCodeCell&) const = default;
};

/// Logical bits of both codes: word bits MSB first followed by the parity bit.
struct OffsetCodeBits {
  std::vector<bool> x;
  std::vector<bool> y;
  bool operator==(const OffsetCodeBits&) const = default;
};

/// A quantised offset: codes, the offsets they stand for and their bits.
struct OffsetCodeWord {
  int xCode = 0;
  int yCode = 0;
  double xUm = 0;  ///< xCode · stepUm
  double yUm = 0;  ///< yCode · stepUm
  OffsetCodeBits bits;
  bool operator==(const OffsetCodeWord&) const = default;
};

/// Largest valid X / Y code for this LCD and layout (see "Quantisation" above).
int maxOffsetCodeX(const LcdGeometry& lcd, const OffsetCodeLayout& layout);
int maxOffsetCodeY(const LcdGeometry& lcd, const OffsetCodeLayout& layout);
/// Quantises (xUm, yUm) to the nearest code and builds its bits; error TargetErrc::OffsetOutOfRange.
Result<OffsetCodeWord> encodeOffset(double xUm, double yUm, const LcdGeometry& lcd,
                                    const OffsetCodeLayout& layout = {});
/// Decodes word + parity bits; errors TargetErrc::BadBitCount, TargetErrc::ParityErrorX/TargetErrc::ParityErrorY,
/// TargetErrc::OffsetOutOfRange.
Result<OffsetCodeWord> decodeOffsetBits(const OffsetCodeBits& bits, const LcdGeometry& lcd,
                                        const OffsetCodeLayout& layout = {});
/// The 3 elements (lit?) of one symbol (Fig 6.5): 1 → (1, 0, 1), 0 → (0, 1, 0).
std::array<bool, 3> offsetSymbolElements(bool bit);
/// The bit of 3 read elements; error TargetErrc::InvalidSymbol for any other pattern.
Result<bool> decodeOffsetSymbol(const std::array<bool, 3>& elements);
/// Every element (lit and dark) of both codes for `word`, start markers first.
std::vector<OffsetCodeCell> offsetCodeCells(const OffsetCodeWord& word, const OffsetCodeLayout& layout = {});

}  // namespace mtp
