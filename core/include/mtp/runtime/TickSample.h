#pragma once
// One control tick as recorded for plots and run files (all positions in stage axes, µm / rad,
// relative to the start; LCD-frame quantities are marked).

#include <array>
#include <cstdint>
#include <limits>

#include "mtp/geometry/Pose2.h"
#include "mtp/target/TargetLayout.h"

namespace mtp {

/// Per-tick sample of the control loop (f_c).
struct TickSample {
  std::int64_t tNs = 0;                    ///< monotonic time of the tick
  Pose2 desired;                           ///< path point being commanded (stage axes)
  Pose2 reference;                         ///< loop reference for x̄ (x_ref, LCD-relative; hybrid: target − command)
  Pose2 model;                             ///< model output x̂ (predicted x̄)
  Pose2 measured;                          ///< latest measurement x̄ (held between frames)
  Pose2 correction;                        ///< d̄ = x̄ − x̂ at the exposure time, applied since the last frame
  Pose2 feedback;                          ///< ŝ = x̂ + d̄ (or the encoder / held measurement)
  Pose2 truth;                             ///< true stage pose, geometric errors included (simulation)
  std::array<double, 3> voltage{0, 0, 0};  ///< drive output, V
  std::array<double, 3> encoder{0, 0, 0};  ///< encoder-derived axis positions, µm / rad
  TargetPlacement target;                  ///< target shown on the LCD
  double quality = 0;                      ///< quality of the latest estimate (0 = none, 1 = good)
  /// ē = x̄_ideal − ŝ of eq. 6.16–6.18 (LCD axes, µm); simulated bench with vision feedback only,
  /// else NaN (no truth to compare with: never a 0 that reads as a perfect predictor)
  std::array<double, 2> predictorErrorUm{std::numeric_limits<double>::quiet_NaN(),
                                         std::numeric_limits<double>::quiet_NaN()};
  std::uint32_t faults = 0;  ///< faults of the run so far (bit i = Fault(i)); ticks go on after a fault
  bool operator==(const TickSample&) const = default;
};

}  // namespace mtp
