#pragma once
// The host/display role of Fig 6.11 (H_m, Fig 6.2/6.6, eq. 6.3): at every target slot (f_T.P.) it
// turns the path command into the target the LCD shows.
//   hybrid:       the target for the command half a slot ahead (never more than one LCD step per
//                 axis beyond the command now, so that the loop's reference stays within reach);
//   digital code: the command advances by one slot of path time (at most one LCD step per axis)
//                 and waits while the loop is still far from the last command (Fig 6.12 wait
//                 time); the fine remainder is drawn as the quantised code offset (eq. 6.3).
// It keeps the shown target, its displacement from the start target (LCD µm), the drawn offset and
// Σ jumps of (target − offset), the shift that re-initialises the model (eq. 6.11).
// A value-type block: slot() does no allocation, I/O or clock reads. Units: µm (LCD axes for the
// target, stage axes for commands), s, ns.

#include <Eigen/Core>
#include <cstdint>

#include "mtp/command/CommandProtocol.h"
#include "mtp/command/CommandSplitter.h"
#include "mtp/command/PathPlan.h"
#include "mtp/target/LcdGeometry.h"
#include "mtp/target/OffsetCode.h"
#include "mtp/target/TargetState.h"

namespace mtp {

/// Fixed parameters of the host role.
struct HostProtocolParams {
  CommandProtocol protocol = CommandProtocol::Hybrid;
  LcdGeometry lcd;
  OffsetCodeLayout code;      ///< digital code: the code's step and extent
  TargetPlacement start;      ///< the start target (centre of the LCD)
  double slotPeriodS = 0.01;  ///< 1 / f_T.P.
};

/// What the loop gives the host at a slot.
struct HostSlotInput {
  const PathPlan* path = nullptr;        ///< the plan (relative to the start), not owned
  Eigen::Vector2d jogUm{0, 0};           ///< jog added to the plan, stage µm
  bool running = true;                   ///< the run is running (not paused)
  bool waitForLoop = false;              ///< digital code: hold while the loop is far from the command
  Eigen::Vector2d loopPositionUm{0, 0};  ///< the loop's position estimate (x̂_pos + d̄), stage µm
};

/// Host role: path command → displayed target.
class HostProtocol {
 public:
  explicit HostProtocol(const HostProtocolParams& params);

  /// One target slot at time tNs; `pathT` (path progress τ, s) is advanced by the digital-code
  /// protocol. Returns true when the displayed target changed (show shown() now).
  bool slot(std::int64_t tNs, const HostSlotInput& in, double& pathT);
  /// Re-issues the target for the command at τ = pathT (hybrid jog). True when it changed.
  bool reissue(const HostSlotInput& in, double pathT);
  /// Digital code: moves the carried command of one axis (0 = X, 1 = Y) by deltaUm (jog).
  void jogDigital(int axis, double deltaUm);

  const TargetState& shown() const { return shown_; }
  /// Stamps the time the shown target became visible (what the target sink reported).
  void setShownNs(std::int64_t tNs) { shown_.shownNs = tNs; }
  Eigen::Vector2d targetUm() const { return targetUm_; }            ///< shown target − start target, LCD µm
  Eigen::Vector2d offsetUm() const { return offsetUm_; }            ///< drawn code offset, LCD µm
  Eigen::Vector2d cumShiftUm() const { return cumShift_; }          ///< Σ jumps of (target − offset), LCD µm
  Eigen::Vector2d digitalCommandUm() const { return digitalCmd_; }  ///< digital code: stage µm
  /// Digital code: the average command velocity of the last slot (µm/s), fed forward until the next.
  Eigen::Vector2d digitalVelocity() const { return digitalVel_; }
  const CommandSplitter& splitter() const { return splitter_; }
  const HostProtocolParams& params() const { return params_; }

 private:
  /// Longest look-ahead l ≤ maxS (halved up to 30 times) whose command moves at most one LCD
  /// step per axis from the command at pathT.
  double lookAhead(const HostSlotInput& in, double pathT, double maxS) const;
  Eigen::Vector2d commandAt(const HostSlotInput& in, double tau) const;
  bool show(const CommandSplit& split, const Eigen::Vector2d& offset, std::int64_t tNs);

  HostProtocolParams params_;
  CommandSplitter splitter_;
  TargetState shown_;
  Eigen::Vector2d targetUm_{0, 0};
  Eigen::Vector2d offsetUm_{0, 0};
  Eigen::Vector2d cumShift_{0, 0};
  Eigen::Vector2d digitalCmd_{0, 0};
  Eigen::Vector2d digitalVel_{0, 0};
  int maxCodeX_ = 0, maxCodeY_ = 0;
};

}  // namespace mtp
