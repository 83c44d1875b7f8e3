#pragma once
// StageDriver over the simulated XYθ_Z stage (control/XYThetaStage): voltages held for one control
// period, advance() integrates the plant, truePose() includes the geometric errors.

#include "mtp/control/XYThetaStage.h"
#include "mtp/hw/StageDriver.h"

namespace mtp {

/// The built-in simulated stage.
class SimulatedStageDriver final : public StageDriver {
 public:
  explicit SimulatedStageDriver(const XYThetaStageParams& params = {});

  Status drive(const std::array<double, 3>& volts) override;
  StageReadout read() const override;
  void stop() override { volts_ = {0, 0, 0}; }
  /// Steps the stage once per control period (dtS must equal the plant's dtS).
  void advance(double dtS) override;
  Pose2 truePose() const override { return stage_.truePose(); }
  std::string describe() const override { return "simulated XYθ stage"; }
  const XYThetaStage& stage() const { return stage_; }
  std::array<std::int64_t, 3> encoderCounts() const { return stage_.encoderCounts(); }

 private:
  XYThetaStage stage_;
  std::array<double, 3> volts_{0, 0, 0};
};

}  // namespace mtp
