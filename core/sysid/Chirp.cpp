// The chirp excitation of Fig 5.2.
#include "mtp/sysid/Chirp.h"

#include <cmath>
#include <numbers>

namespace mtp {

std::vector<ChirpSegment> dissertationChirpSegments() {
  return {{20.0, 3.0}, {12.5, 3.0}, {10.0, 3.0}, {3.3, 3.0}, {2.0, 3.0}, {1.25, 3.0}, {1.0, 6.0}, {0.5, 6.0}};
}

std::vector<double> chirpSignal(const ChirpParams& params, double dtS) {
  std::vector<double> u;
  if (!(dtS > 0)) return u;
  for (const ChirpSegment& s : params.segments) {
    const auto n = static_cast<long>(std::llround(s.durationS / dtS));
    for (long i = 1; i <= n; ++i)
      u.push_back(params.amplitudeV * std::sin(2.0 * std::numbers::pi * s.frequencyHz * static_cast<double>(i) * dtS));
  }
  return u;
}

}  // namespace mtp
