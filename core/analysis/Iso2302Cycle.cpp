// iso2302Cycle(): the linear test cycle of ISO 230-2 (see Iso2302Cycle.h).
#include "mtp/analysis/Iso2302Cycle.h"
#include "mtp/analysis/AnalysisErrc.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace mtp {

Result<std::vector<Iso2302Stop>> iso2302Cycle(std::vector<double> targetsUm, int repeats, double overrunUm) {
  using R = Result<std::vector<Iso2302Stop>>;
  if (targetsUm.size() < 2) return R::fail(AnalysisErrc::Iso230Input, "at least 2 target positions are needed");
  for (double t : targetsUm)
    if (!std::isfinite(t)) return R::fail(AnalysisErrc::Iso230Input, "a target position is not a finite number");
  std::sort(targetsUm.begin(), targetsUm.end());
  if (std::adjacent_find(targetsUm.begin(), targetsUm.end()) != targetsUm.end())
    return R::fail(AnalysisErrc::Iso230Input, "a target position is given twice");
  if (repeats < 2)
    return R::fail(AnalysisErrc::Iso230Input, "at least 2 repeats are needed, got " + std::to_string(repeats));
  if (!(overrunUm > 0) || !std::isfinite(overrunUm))
    return R::fail(AnalysisErrc::Iso230Input, "the overrun must be > 0 µm");
  const int m = static_cast<int>(targetsUm.size());
  std::vector<Iso2302Stop> stops;
  stops.reserve(static_cast<std::size_t>(repeats * (2 * m + 2)));
  for (int j = 0; j < repeats; ++j) {
    stops.push_back({targetsUm.front() - overrunUm, 0, -1, j});
    for (int i = 0; i < m; ++i) stops.push_back({targetsUm[static_cast<std::size_t>(i)], +1, i, j});
    stops.push_back({targetsUm.back() + overrunUm, 0, -1, j});
    for (int i = m - 1; i >= 0; --i) stops.push_back({targetsUm[static_cast<std::size_t>(i)], -1, i, j});
  }
  return stops;
}

}  // namespace mtp
