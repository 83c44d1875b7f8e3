#pragma once
// The bench of `mtp simulate --stage SPEC`: a real StageLink drive (hw/StageLinkDriver: a board or
// `mtp stage-emulator`) with its device clock, and — because no real camera watches that stage —
// the simulated LCD and synthetic camera of the run's simulated bench, the camera rendering the LCD
// where the device's encoders say the stage was at the exposure (StageLinkDriver::encoderAt).
// So the vision closes the loop on the stage the device moved; what the camera cannot see is what
// the encoders cannot see either (the simulated stage's geometric errors, hence refused here).
// Thread: built on the command's thread; the run's threads use bench().

#include <memory>
#include <string>

#include "mtp/base/Result.h"
#include "mtp/hw/Bench.h"
#include "mtp/hw/StageLinkDriver.h"
#include "mtp/io/Setup.h"
#include "mtp/runtime/RunConfig.h"
#include "mtp/sim/SimulatedBench.h"

namespace mtp::cli {

/// StageLink stage + device clock + simulated LCD and camera.
class StageLinkBench {
 public:
  /// Opens the drive (errors of StageLinkDriver::open) and checks that its control period is the
  /// run's (CliErrc::StagePeriod naming both).
  static Result<std::unique_ptr<StageLinkBench>> open(const Setup& setup, const RunConfig& config,
                                                      const std::string& spec);
  Bench bench();
  StageLinkDriver& driver() { return *driver_; }

 private:
  StageLinkBench() = default;
  std::unique_ptr<SimulatedBench> sim_;  // the LCD (the run's target layout) and the optics' truth
  std::unique_ptr<StageLinkDriver> driver_;
  std::unique_ptr<SimulatedCamera> camera_;
};

}  // namespace mtp::cli
