#pragma once
// H_m (Fig 6.2, 6.6): a stage command (stage axes, µm) is rotated into LCD axes and split into a
// target displacement that the LCD can show (a multiple of one stripe, H/3, in X and of one pixel,
// V, in Y) and a fine remainder:  command_lcd = target + fine.
// The target is the smallest multiple not below the command ("the smallest integer number of pixels
// that is larger than the command", § Hybrid protocol), so fine ∈ (−step, 0] and the code offset
// = −fine ∈ [0, step).
//   hybrid protocol:       reference for the measured x̄ = target − command_lcd = −fine (Fig 6.6)
//   digital-code protocol: x̄ reference 0, offset −fine drawn in the target (eq. 6.3)

#include <Eigen/Core>

#include "mtp/target/LcdGeometry.h"

namespace mtp {

/// Result of H_m for one command, LCD axes (µm). target + fine = command.
struct CommandSplit {
  Eigen::Vector2d commandLcdUm{0, 0};  ///< the command rotated into LCD axes
  Eigen::Vector2d targetUm{0, 0};      ///< target displacement (multiple of the steps)
  Eigen::Vector2d fineUm{0, 0};        ///< command − target; −step < fine ≤ 0 per axis
  int stripeSteps = 0;                 ///< target X in stripes (H/3)
  int rowSteps = 0;                    ///< target Y in rows (V)
  bool operator==(const CommandSplit&) const = default;
};

/// H_m: LCD geometry (steps) and the angle of the LCD +X axis in stage axes.
class CommandSplitter {
 public:
  /// `lcdAngleRad`: angle of the LCD +X axis measured in stage axes (x_stage = R(α)·x_lcd).
  explicit CommandSplitter(const LcdGeometry& lcd, double lcdAngleRad = 0.0);

  /// Splits a stage-axes command (µm displacement from the start).
  CommandSplit split(const Eigen::Vector2d& commandStageUm) const;
  /// Stage axes → LCD axes: x̃ = R(α)ᵀ·x.
  Eigen::Vector2d toLcd(const Eigen::Vector2d& stageUm) const;
  /// LCD axes → stage axes: x = R(α)·x̃.
  Eigen::Vector2d toStage(const Eigen::Vector2d& lcdUm) const;
  double stepXUm() const { return stepX_; }
  double stepYUm() const { return stepY_; }

 private:
  double stepX_;
  double stepY_;
  double angle_;
};

}  // namespace mtp
