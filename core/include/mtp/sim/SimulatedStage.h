#pragma once
// The simulated XYθ stage behind the StageDriver interface: voltages held for one control period,
// each axis the continuous DC motor of eq. 5.5 discretised exactly (ZOH: position integrator at
// z = 1, so with 0 V the stage brakes on its back-EMF with its mechanical time constant 1/α),
// quantized encoders, optional friction, geometric errors and limit switches.
// advance() is the bench clock's hook (not part of StageDriver). The true pose is recorded with its
// time in a ring so that a camera exposed at time t sees the stage where it was at t (pull).
// Threads: the control thread calls drive/read/stop/advance; truePoseAt() may be called from a
// vision thread (guarded by a mutex held for a copy).

#include <array>
#include <mutex>
#include <optional>
#include <string>

#include "mtp/base/TimedRing.h"
#include "mtp/control/XYThetaStage.h"
#include "mtp/geometry/Pose2.h"
#include "mtp/hw/StageDriver.h"
#include "mtp/sim/SimulationTruth.h"

namespace mtp {

/// The built-in simulated stage.
class SimulatedStage final : public StageDriver {
 public:
  explicit SimulatedStage(const SimulationTruth& truth);

  Status drive(const std::array<double, 3>& volts) override;
  StageReadout read() const override;
  void stop() override { volts_ = {0, 0, 0}; }
  std::string describe() const override { return "simulated XYθ stage"; }

  /// Restarts the stage's time base at t0Ns (the pose is kept).
  void startAt(std::int64_t t0Ns);
  /// Integrates the plant over one control period; time advances by the period.
  void advance();
  std::int64_t timeNs() const { return timeNs_; }
  std::int64_t periodNs() const { return periodNs_; }

  /// True stage pose now (stage axes, geometric errors included).
  Pose2 truePose() const { return stage_.truePose(); }
  /// True pose at time tNs (the newest sample at or before it; the current pose when tNs is before
  /// the kept history). Any thread.
  Pose2 truePoseAt(std::int64_t tNs) const;
  /// True pose at time tNs, interpolated linearly between the two plant samples around it (a
  /// camera exposed between two control periods); nullopt when the plant has not reached tNs yet.
  /// Before the kept history: the current pose (as truePoseAt). Any thread.
  std::optional<Pose2> interpolatedTruePoseAt(std::int64_t tNs) const;
  /// Axis speeds now (µm/s, µm/s, rad/s).
  std::array<double, 3> speed() const;
  const XYThetaStage& plant() const { return stage_; }
  const std::array<double, 3>& volts() const { return volts_; }

 private:
  XYThetaStage stage_;
  std::array<double, 3> volts_{0, 0, 0};
  double limitXUm_ = 0, limitYUm_ = 0;
  std::uint32_t limitFaults_ = 0;
  std::int64_t timeNs_ = 0;
  std::int64_t periodNs_ = 1'000'000;
  mutable std::mutex historyMutex_;
  TimedRing<Pose2, 8192> history_;
  std::int64_t historyOriginNs_ = 0;  // the sample grid: historyOriginNs_ + k·periodNs_ (guarded)
  std::int64_t historyNewestNs_ = 0;  // the newest sample's time (guarded)
};

}  // namespace mtp
