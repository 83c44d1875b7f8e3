#pragma once
// The drive of the XYθ stage, as the control loop sees it.
// Contract a real drive implements:
//   - drive(volts) sets the motor voltages (X, Y: µm-axes, θ: rotary) for the next control period;
//     values beyond ±saturation are clipped by the caller; must return within a few µs (no I/O wait).
//   - read() returns the latest encoder positions (µm for X/Y via L_CAM, rad for θ), sampled at
//     the start of the control period, and a fault flag (amplifier fault, limit switch).
//   - stop() sets all voltages to zero immediately (e-stop); it must work from any state.
//   - advance(dt) is the simulation hook (integrates the plant over one control period); a real
//     drive ignores it.
// Not thread-safe: only the control thread calls it.

#include <array>
#include <string>

#include "mtp/base/Result.h"
#include "mtp/geometry/Pose2.h"

namespace mtp {

/// Encoder readout of the three axes.
struct StageReadout {
  std::array<double, 3> encoder{0, 0, 0};  ///< X µm, Y µm, θ rad (axis coordinates)
  bool fault = false;
  bool operator==(const StageReadout&) const = default;
};

/// Motor drive + encoders of an XYθ stage.
class StageDriver {
 public:
  virtual ~StageDriver() = default;
  virtual Status drive(const std::array<double, 3>& volts) = 0;
  virtual StageReadout read() const = 0;
  virtual void stop() = 0;
  /// Simulation: integrate the plant over dtS seconds (real drives: no-op).
  virtual void advance(double /*dtS*/) {}
  /// Simulation: true stage pose in stage axes incl. geometric errors (real drives: encoder pose).
  virtual Pose2 truePose() const = 0;
  virtual std::string describe() const = 0;
};

}  // namespace mtp
