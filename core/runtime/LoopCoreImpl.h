#pragma once
// LoopCore's state: the blocks it composes and the run's lifecycle (private to core/runtime).

#include <array>
#include <optional>
#include <vector>

#include "mtp/command/HostProtocol.h"
#include "mtp/runtime/AxisLoop.h"
#include "mtp/runtime/JogAxes.h"
#include "mtp/runtime/LoopCore.h"
#include "mtp/runtime/RunStatistics.h"
#include "mtp/runtime/SafetyMonitor.h"
#include "mtp/runtime/VisionRole.h"
#include "mtp/sim/SimulatedBench.h"

namespace mtp {

struct LoopCore::Impl {
  Impl(const Setup& s, const RunConfig& c, const Bench& b, const SimulatedBench* sim, PathPlan p, HostProtocol h,
       std::array<AxisLoop, 3> axes, SafetyRules rules, std::unique_ptr<VisionWorker> worker)
      : setup(s),
        cfg(c),
        bench(b),
        simulation(sim),
        path(std::move(p)),
        host(std::move(h)),
        vision(c, 1.0 / c.controlHz, std::move(worker)),
        ax(std::move(axes)),
        safety(rules),
        stats(&path, 1.0 / c.controlHz) {
    faults.reserve(kFaultCount);  // fault() never allocates
  }

  Setup setup;
  RunConfig cfg;
  Bench bench;
  const SimulatedBench* simulation;
  TargetSink* display = nullptr;
  PathPlan path;  // relative to the start
  HostProtocol host;
  VisionRole vision;
  std::array<AxisLoop, 3> ax;
  SafetyMonitor safety;
  RunStatistics stats;

  double dt = 0.001;
  std::int64_t periodNs = 1'000'000;
  std::int64_t startNs = 0;
  std::uint64_t tickIndex = 0;
  std::int64_t nextSlotNs = 0;
  std::int64_t slotPeriodNs = 10'000'000;
  double pathT = 0;  // path progress τ, s
  bool pathEndReached = false;
  double endReachedS = 0;
  JogAxes jogAxes;                             // the ramped jog, stepped in step() while paused / idle
  std::uint64_t jogCommands = 0;               // jog commands taken (applied or refused)
  Eigen::Vector2d jog{0, 0};                   // = jogAxes' X/Y offsets after this tick's step, µm
  double jogTheta = 0;                         // = jogAxes' θ offset, rad
  std::array<double, 3> pathCommand{0, 0, 0};  // last tick's command without the jog (µm, µm, rad)
  std::array<double, 3> countUnit{1, 1, 1};    // encoder count size per axis (µm, µm, rad)

  RunState state = RunState::Running;
  bool eStopLatched = false;
  bool stopRequested = false;
  bool linkLost = false;
  std::int64_t consecutiveMissed = 0;
  std::vector<Fault> faults;
  bool finished = false;
  double completionS = 0;
  double maxDurationS = 0;
  std::optional<ControllerParams> pendingParams;

  std::int64_t lastValidNs = 0;
  bool sawValidFrame = false;
  std::array<double, 2> encoderAtValid{0, 0};  // encoder X/Y when the last valid frame arrived
  // After a fault (other than a latched e-stop) the loop keeps ticking under zero drive, recorded,
  // until the stage is still (< 1 µm/s over 0.1 s) or 1 s has passed: how far it coasted is seen.
  double faultEndS = -1;  // run time just after the first fault's tick
  bool coastEnded = false;
  std::int64_t coastRefNs = -1;
  std::array<double, 2> coastRef{0, 0};
  std::uint32_t faultBits = 0;
  FrameSample lastFrame;
  TickSample last;
  std::function<void(const TickSample&)> tickObs;
  std::function<void(const FrameSample&)> frameObs;

  double timeS() const { return static_cast<double>(tickIndex) * dt; }
  std::int64_t now() const { return startNs + static_cast<std::int64_t>(tickIndex) * periodNs; }
  HostSlotInput hostInput(const std::array<double, 3>& loopPosition) const;
  void fault(Fault f);
  void showTarget(std::int64_t t);
  /// Applies a delivered frame; `after` (or null): what was shown after a target change inside
  /// the frame's exposure window (VisionRole::deliver).
  void applyFrame(const FrameSample& frame, Eigen::Vector2d shiftAtExposure, const ShownTarget* after, std::int64_t t);
  void applyPendingParams();
  /// Advances the jog one period (paused or idle with the drive on; otherwise it holds still);
  /// re-issues the target for the jogged command. Returns the jog velocity of X, Y, θ.
  std::array<double, 3> stepJog(std::int64_t t, const std::array<double, 3>& loopPosition);
  void step();
};

}  // namespace mtp
