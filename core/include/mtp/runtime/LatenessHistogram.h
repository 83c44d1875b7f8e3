#pragma once
// Lateness of the control ticks against their schedule, in O(1) per tick and fixed memory: a
// histogram with 1 µs bins up to 1 ms and logarithmic bins (8 per octave) above, to 100 s.
// Percentiles are read from the bins (upper bin edge: an upper bound, exact to 1 µs below 1 ms and
// to 9 % above); the maximum is exact. Never allocates after construction; not thread-safe.

#include <array>
#include <cstdint>

namespace mtp {

/// Histogram of tick lateness, µs.
class LatenessHistogram {
 public:
  /// Records one tick `latenessUs` late (negative = early, counted as 0).
  void add(double latenessUs);
  /// The p-quantile (0 ≤ p ≤ 1) in µs; 0 when empty.
  double quantileUs(double p) const;
  double maxUs() const { return maxUs_; }
  std::uint64_t count() const { return count_; }

 private:
  static constexpr int kLinearBins = 1000;  // [k, k+1) µs
  static constexpr int kLogBins = 8 * 17;   // 1 ms · 2^(i/8), up to ≈ 131 s
  static int binOf(double us);
  static double upperEdgeUs(int bin);

  std::array<std::uint64_t, kLinearBins + kLogBins + 1> bins_{};
  std::uint64_t count_ = 0;
  double maxUs_ = 0;
};

}  // namespace mtp
