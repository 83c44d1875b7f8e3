#pragma once
// The excitation of chapter 5 (Fig 5.2): sine segments at 20, 12.5, 10, 3.3, 2, 1.25, 1 and 0.5 Hz,
// 3 s each except the last two (6 s), 30 s in total, sampled at the controller rate.

#include <vector>

namespace mtp {

/// One constant-frequency segment of the chirp.
struct ChirpSegment {
  double frequencyHz = 1.0;
  double durationS = 1.0;
  bool operator==(const ChirpSegment&) const = default;
};

/// The dissertation's eight segments (30 s).
std::vector<ChirpSegment> dissertationChirpSegments();

/// Chirp parameters: u(t) = amplitude·sin(2πf·(t − t_segment start)), phase restarting at each segment.
struct ChirpParams {
  double amplitudeV = 5.0;
  std::vector<ChirpSegment> segments = dissertationChirpSegments();
  bool operator==(const ChirpParams&) const = default;
};

/// Samples u_n for n = 1 … N at period dtS (u_n is the voltage held during step n).
std::vector<double> chirpSignal(const ChirpParams& params, double dtS);

}  // namespace mtp
