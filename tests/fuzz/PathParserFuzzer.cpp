// libFuzzer target: arbitrary bytes → the path parsers (first byte: 'c' CSV, anything else
// G-code), then checkPathLimits. Contract under test: hostile path text is refused with an error
// naming the line, never a crash, hang or unbounded allocation (the limits are checked before a
// line is sampled); a plan that parses keeps the limits it was parsed under, is finite and its
// time increases strictly.
// Seed corpus: tests/fuzz/corpus/path_parser/.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "mtp/command/PathLimits.h"
#include "mtp/command/PathLoader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const bool csv = data[0] == 'c';
  const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  mtp::PathLimits limits;
  limits.maxPoints = 200000;  // a few MB per input: keeps the fuzzer fast, the checks the same
  const auto plan =
      csv ? mtp::parsePathCsv(text, "fuzz.csv", limits) : mtp::parseGcode(text, "fuzz.nc", 2000.0, 0.01, limits);
  if (!plan.ok()) {
    if (plan.error().message.empty()) std::abort();  // an error says what is wrong
    return 0;
  }
  const auto& pts = plan->points;
  if (pts.empty() || pts.size() > limits.maxPoints) std::abort();
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const auto& p = pts[i];
    if (!std::isfinite(p.tS) || !std::isfinite(p.xUm) || !std::isfinite(p.yUm) || !std::isfinite(p.thetaRad))
      std::abort();
    if (i > 0 && !(p.tS > pts[i - 1].tS)) std::abort();
  }
  if (pts.back().tS - pts.front().tS > limits.maxDurationS) std::abort();
  (void)mtp::checkPathLimits(plan->relativeToStart(), limits);
  return 0;
}
