#pragma once
// The drive of the XYθ stage, as the control loop sees it: one of the Bench interfaces (Bench.h).
// Contract a drive implements (simulated or real, e.g. StageLink):
//   - drive(volts) sets the motor voltages (X, Y: leadscrew axes, θ: rotary) for the next control
//     period; values beyond ±saturation are clipped by the caller; returns within a few µs (no I/O
//     wait: a real drive queues the command for its link); a non-finite voltage is refused and the
//     drive stopped.
//   - read() returns the latest encoder positions (µm for X/Y via L_CAM, rad for θ), sampled at
//     the start of the control period, and the drive's fault bits (limit switches, amplifier,
//     watchdog, e-stop input, link).
//   - stop() sets all voltages to zero immediately (e-stop); it works from any state.
// There are no simulation hooks here: a simulated stage is advanced by its bench's clock, and its
// truth is read beside the data path (sim/SimulatedBench.h). Not thread-safe: only the control
// thread calls it.

#include <array>
#include <cstdint>
#include <string>

#include "mtp/base/Result.h"

namespace mtp {

/// Fault bits of a stage drive (StageReadout::faults).
enum class StageFault : std::uint32_t {
  LimitX = 1u << 0,      ///< X limit switch
  LimitY = 1u << 1,      ///< Y limit switch
  LimitTheta = 1u << 2,  ///< θ limit switch
  Amplifier = 1u << 3,   ///< amplifier fault
  Watchdog = 1u << 4,    ///< the drive zeroed itself: no command in time (latched by the device)
  EStopInput = 1u << 5,  ///< the hardware e-stop input is open
  Link = 1u << 6,        ///< no frame from the device for too long
};

/// Encoder readout of the three axes and the drive's fault bits.
struct StageReadout {
  std::array<double, 3> encoder{0, 0, 0};  ///< X µm, Y µm, θ rad (axis coordinates)
  std::uint32_t faults = 0;                ///< StageFault bits; 0 = healthy
  bool fault() const { return faults != 0; }
  bool has(StageFault f) const { return (faults & static_cast<std::uint32_t>(f)) != 0; }
  bool operator==(const StageReadout&) const = default;
};

/// Motor drive + encoders of an XYθ stage.
class StageDriver {
 public:
  virtual ~StageDriver() = default;
  virtual Status drive(const std::array<double, 3>& volts) = 0;
  virtual StageReadout read() const = 0;
  virtual void stop() = 0;
  virtual std::string describe() const = 0;
};

}  // namespace mtp
