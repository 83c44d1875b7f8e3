#pragma once
// The ISO 230-2 linear test cycle of one axis: for each of n repeats, an overrun below the lowest
// target, the targets P_1 … P_m in ascending order (each approached ↑), an overrun above the
// highest, the targets P_m … P_1 (each approached ↓). The overrun (reversal) stops are not
// measured: they make every approach come from the same side. Plain data, any thread.

#include <vector>

#include "mtp/base/Result.h"

namespace mtp {

/// One stop of the cycle.
struct Iso2302Stop {
  double positionUm = 0;
  int direction = 0;  ///< +1 approached ↑, −1 approached ↓, 0 overrun (not measured)
  int target = -1;    ///< index into the ascending targets, −1 for an overrun
  int repeat = 0;     ///< 0 … n − 1
};

/// The cycle through `targetsUm` (any order; sorted ascending here), `repeats` times, with
/// overruns `overrunUm` beyond the ends. Errors AnalysisErrc::Iso230Input: fewer than 2 targets, repeated
/// or non-finite targets, repeats < 2, overrun ≤ 0 or not finite.
Result<std::vector<Iso2302Stop>> iso2302Cycle(std::vector<double> targetsUm, int repeats, double overrunUm);

}  // namespace mtp
