#pragma once
// What the host puts on the LCD: the target placement and (digital-code protocol) the offset code.

#include <cstdint>

#include "mtp/target/TargetLayout.h"

namespace mtp {

/// One displayed target image. codeX/codeY = −1: no embedded code.
struct TargetState {
  TargetPlacement placement;
  int codeX = -1;              ///< offset code word along LCD X (Table 6.1: 5 bits)
  int codeY = -1;              ///< offset code word along LCD Y (Table 6.1: 7 bits)
  std::int64_t shownNs = 0;    ///< when it became visible (monotonic ns)
  std::uint64_t sequence = 0;  ///< increments with every change
  bool operator==(const TargetState&) const = default;
};

}  // namespace mtp
