#pragma once
// The hardware a calibration works on: a Bench (hw/Bench.h: stage drive, camera, target sink and
// clock; simulated or real), the profile in use, the control period, the e-stop latch and the
// travel allowed. Procedures never touch the hardware except through a rig; drive() refuses while
// the e-stop is latched and then stops the stage.
// Threads: the worker that runs the procedure calls everything; engageEStop()/eStopEngaged() may be
// called from any thread (the GUI's stop button).

#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>

#include "mtp/base/Result.h"
#include "mtp/hw/Bench.h"
#include "mtp/hw/MonotonicClock.h"
#include "mtp/io/Setup.h"
#include "mtp/target/TargetLayout.h"

namespace mtp {

/// Whether the rig's bench is the simulation (recorded in calibration run files) or hardware.
enum class RigPacing { Simulated, RealTime };

/// Travel the calibration may use, relative to the position at preflight (stage axes). The rig
/// takes X/Y from the profile's "safety.travel_x_um"/"travel_y_um" when present.
struct RigTravel {
  double xUm = 10000;
  double yUm = 10000;
  double thetaRad = 7.0;  ///< rotary camera mount: a full turn and some
  bool operator==(const RigTravel&) const = default;
};

/// Hardware + profile + clock of one calibration session (see the file comment).
class CalibrationRig {
 public:
  /// The bench's stage, camera, target may be null when a procedure does not need them (it then
  /// fails its preflight with a clear message); without a clock the rig paces on the host's
  /// monotonic clock. Not owned.
  CalibrationRig(Setup setup, const Bench& bench, RigPacing pacing = RigPacing::Simulated,
                 double controlPeriodS = 0.001);

  const Setup& setup() const { return setup_; }
  StageDriver* stage() const { return bench_.stage; }
  Camera* camera() const { return bench_.camera; }
  TargetSink* targetSink() const { return bench_.target; }
  double controlPeriodS() const { return periodS_; }
  RigPacing pacing() const { return pacing_; }
  RigTravel& travel() { return travel_; }
  const RigTravel& travel() const { return travel_; }

  /// One control period: waits on the bench's clock for the next period boundary (a simulated
  /// bench's clock advances the plant by the period instead of sleeping; late periods are not made
  /// up).
  void tick();
  /// Monotonic time of the rig, ns (virtual time in simulation).
  std::int64_t nowNs() const { return nowNs_; }

  /// Sets drive voltages (clamped to the profile's saturation by the caller); refuses with
  /// "estop" while the e-stop is latched (and stops the stage), "no_stage" without a stage. Reads
  /// the stage first (a device-clocked drive answers the newest frame read).
  Status drive(const std::array<double, 3>& volts);
  /// Drive 0 on every axis, immediately.
  void stop();
  /// Encoder readout; zeros without a stage.
  StageReadout read() const;

  /// Shows the target at `placement` with the current layout; returns when it is visible.
  Result<std::int64_t> showTarget(const TargetPlacement& placement);
  /// Changes the layout (polarity) of the displayed target; CalibErrc::Unsupported when the sink cannot.
  Status setLayout(const TargetLayout& layout);
  const TargetLayout& layout() const { return layout_; }
  /// The hook that applies a layout change to the sink (the simulated rig / the target window).
  void setLayoutHook(std::function<Status(const TargetLayout&)> hook) { layoutHook_ = std::move(hook); }
  /// Captures one frame at the current time. On a real-time rig (a device-clocked drive whose
  /// watchdog expects an answer every period) it stops a driven stage first: the procedure's
  /// thread does not answer the device while it captures and estimates; its next drive() resumes.
  Result<CameraFrame> capture();

  /// Latches the e-stop (any thread): the next drive() stops the stage.
  void engageEStop() { eStop_->store(true); }
  /// Clears the latch (worker thread, on an explicit user action).
  void resetEStop() { eStop_->store(false); }
  bool eStopEngaged() const { return eStop_->load(); }

  /// Centre placement on the LCD (the vertical line on the middle stripe, middle row).
  TargetPlacement centrePlacement() const;

 private:
  Setup setup_;
  Bench bench_;
  MonotonicClock hostClock_;  // the clock when the bench has none
  RigPacing pacing_;
  double periodS_;
  RigTravel travel_;
  std::int64_t nowNs_ = 0;
  bool driving_ = false;  // a drive() since the last stop()
  std::uint64_t targetSequence_ = 0;
  TargetLayout layout_;
  std::function<Status(const TargetLayout&)> layoutHook_;
  std::shared_ptr<std::atomic<bool>> eStop_ = std::make_shared<std::atomic<bool>>(false);
};

}  // namespace mtp
