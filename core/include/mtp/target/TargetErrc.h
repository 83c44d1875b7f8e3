#pragma once
// Error codes of the target layout and the embedded offset code (DESIGN.md "Errors"). Each value's stable snake_case
// name is what JSON output and logs carry (Error::name()); the message says the rest.

#include "mtp/base/ErrorCode.h"

namespace mtp {

/// Error codes of the target layout and the embedded offset code.
enum class TargetErrc {
  BadBitCount = 1,
  BadIntensity,
  BadLcd,
  InvalidSymbol,
  OffsetOutOfRange,
  ParityErrorX,
  ParityErrorY,
  PlacementOutOfLcd,
};

template <>
struct ErrcTable<TargetErrc> {
  static constexpr const char* kArea = "target";
  static constexpr ErrcName<TargetErrc> kNames[] = {
      {TargetErrc::BadBitCount, "bad_bit_count"},
      {TargetErrc::BadIntensity, "bad_intensity"},
      {TargetErrc::BadLcd, "bad_lcd"},
      {TargetErrc::InvalidSymbol, "invalid_symbol"},
      {TargetErrc::OffsetOutOfRange, "offset_out_of_range"},
      {TargetErrc::ParityErrorX, "parity_error_x"},
      {TargetErrc::ParityErrorY, "parity_error_y"},
      {TargetErrc::PlacementOutOfLcd, "placement_out_of_lcd"},
  };
};

static_assert(errcTableIsValid<TargetErrc>());

}  // namespace mtp
