#include "mtp/target/OffsetCode.h"
#include "mtp/target/TargetErrc.h"

#include <gtest/gtest.h>

#include <set>
#include <tuple>

using namespace mtp;

TEST(OffsetCode, RangesFollowTable6_1) {
  const LcdGeometry lcd;                   // 294 × 294 µm
  EXPECT_EQ(maxOffsetCodeX(lcd, {}), 31);  // 32 codes, 5 bits
  EXPECT_EQ(maxOffsetCodeY(lcd, {}), 97);  // 98 codes, 7 bits
}

TEST(OffsetCode, EncodeDecodeRoundTripsEveryCode) {
  const LcdGeometry lcd;
  for (int x = 0; x <= 31; ++x)
    for (int y = 0; y <= 97; y += 7) {
      const auto w = encodeOffset(x * 3.0 + 0.4, y * 3.0 - 0.4, lcd);
      ASSERT_TRUE(w.ok());
      EXPECT_EQ(w->xCode, x);
      EXPECT_EQ(w->yCode, y);
      ASSERT_EQ(w->bits.x.size(), 6u);
      ASSERT_EQ(w->bits.y.size(), 8u);
      const auto d = decodeOffsetBits(w->bits, lcd);
      ASSERT_TRUE(d.ok());
      EXPECT_EQ(*d, *w);
      EXPECT_DOUBLE_EQ(d->xUm, x * 3.0);
    }
}

TEST(OffsetCode, WordBitsAreMsbFirstWithEvenParity) {
  const auto w = encodeOffset(3.0 * 0b10110, 3.0 * 0b0000011, LcdGeometry{});
  ASSERT_TRUE(w.ok());
  EXPECT_EQ(w->bits.x, (std::vector<bool>{true, false, true, true, false, true}));
  EXPECT_EQ(w->bits.y, (std::vector<bool>{false, false, false, false, false, true, true, false}));
}

TEST(OffsetCode, RejectsOffsetsOutsideTheRange) {
  const LcdGeometry lcd;
  EXPECT_EQ(encodeOffset(-2.0, 0.0, lcd).error().code, TargetErrc::OffsetOutOfRange);
  EXPECT_EQ(encodeOffset(96.0, 0.0, lcd).error().code, TargetErrc::OffsetOutOfRange);
  EXPECT_EQ(encodeOffset(0.0, 293.0, lcd).error().code, TargetErrc::OffsetOutOfRange);
  EXPECT_TRUE(encodeOffset(94.0, 292.0, lcd).ok());
}

TEST(OffsetCode, EverySingleBitErrorIsReported) {
  const LcdGeometry lcd;
  const auto w = encodeOffset(27.0, 150.0, lcd);
  ASSERT_TRUE(w.ok());
  for (std::size_t i = 0; i < w->bits.x.size(); ++i) {
    OffsetCodeBits b = w->bits;
    b.x[i] = !b.x[i];
    EXPECT_EQ(decodeOffsetBits(b, lcd).error().code, TargetErrc::ParityErrorX);
  }
  for (std::size_t i = 0; i < w->bits.y.size(); ++i) {
    OffsetCodeBits b = w->bits;
    b.y[i] = !b.y[i];
    EXPECT_EQ(decodeOffsetBits(b, lcd).error().code, TargetErrc::ParityErrorY);
  }
  OffsetCodeBits shortBits = w->bits;
  shortBits.x.pop_back();
  EXPECT_EQ(decodeOffsetBits(shortBits, lcd).error().code, TargetErrc::BadBitCount);
  // 7 word bits can say 127 but the range ends at 97.
  OffsetCodeBits big{w->bits.x, {true, true, true, true, true, true, true, true}};
  EXPECT_EQ(decodeOffsetBits(big, lcd).error().code, TargetErrc::OffsetOutOfRange);
}

TEST(OffsetCode, SymbolsAreComplementaryTriples) {
  EXPECT_EQ(offsetSymbolElements(true), (std::array<bool, 3>{true, false, true}));
  EXPECT_EQ(offsetSymbolElements(false), (std::array<bool, 3>{false, true, false}));
  EXPECT_TRUE(*decodeOffsetSymbol({true, false, true}));
  EXPECT_FALSE(*decodeOffsetSymbol({false, true, false}));
  EXPECT_EQ(decodeOffsetSymbol({true, true, true}).error().code, TargetErrc::InvalidSymbol);
}

TEST(OffsetCode, DefaultCellsAvoidLinesAndDotsAndDoNotOverlap) {
  const auto w = encodeOffset(50.0, 200.0, LcdGeometry{});
  ASSERT_TRUE(w.ok());
  const auto cells = offsetCodeCells(*w);
  EXPECT_EQ(cells.size(), 5u + 5u + 6u * 3u + 8u * 3u);
  std::set<std::tuple<int, int, int>> seen;
  const std::set<std::pair<int, int>> dots{{-3, -3}, {3, -3}, {-4, 4}, {4, 4}};
  for (const auto& c : cells) {
    EXPECT_NE(c.dx, 0);
    EXPECT_NE(c.dy, 0);
    EXPECT_FALSE(dots.count({c.dx, c.dy}));
    for (int k = 0; k < 3; ++k)
      if (c.stripe < 0 || c.stripe == k) {
        EXPECT_TRUE(seen.insert({c.dx, c.dy, k}).second) << c.dx << "," << c.dy;
      }
  }
  // The Y start marker: 5 stripes centred on column −7 (right stripe of −8 … left stripe of −6).
  EXPECT_EQ(cells[5].dx, -8);
  EXPECT_EQ(cells[5].stripe, 2);
  EXPECT_EQ(cells[9].dx, -6);
  EXPECT_EQ(cells[9].stripe, 0);
}
