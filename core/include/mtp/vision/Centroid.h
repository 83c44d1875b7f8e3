#pragma once
// Intensity-weighted centroid across a transition (eq. 4.9-4.10, Remark 4.1).

#include <cstddef>
#include <cstdint>

namespace mtp {

/// Eq. 4.10 over samples [begin, end) of a strided 8-bit array: Σ x·(I−b) / Σ (I−b), with the
/// sample index x as coordinate. Returns NaN when the weights sum to ≤ 0.
double intensityCentroid(const std::uint8_t* data, std::ptrdiff_t stride, int begin, int end, double background);

/// Remark 4.1: centroid of the samples above `threshold` only, weights I (not background
/// subtracted), as the dissertation computes it. NaN when no sample is above the threshold.
double thresholdedCentroid(const std::uint8_t* data, std::ptrdiff_t stride, int begin, int end, double threshold);

}  // namespace mtp
