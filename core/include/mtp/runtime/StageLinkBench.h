#pragma once
// The bench of a run or a calibration whose stage is a StageLink drive (hw/StageLinkDriver: a board
// or `mtp stage-emulator`), with the device's clock (Pacing::Device) — and, because no real camera
// watches that stage in this build, the simulated LCD and synthetic camera of the simulated bench,
// the camera rendering the LCD where the device's encoders say the stage was at the exposure
// (StageLinkDriver::encoderAt). So the vision closes the loop on the stage the device moved;
// what the camera cannot see is what the encoders cannot see either (the simulated stage's
// geometric errors: refused by the callers). The one place the CLI (`mtp simulate --stage`,
// `mtp calibrate --stage`), the calibrations (calib/StageLinkRig) and the workbench build such a
// bench.
// The driver is shared: the workbench keeps one connected (Hardware → Stage…) across runs, jogs
// and calibrations; each of them builds its own bench over it. The simulated part (plant unused)
// holds the LCD and the optics' truth.
// A hardware camera (attachCamera: `mtp simulate --stage SPEC --camera SRC`) replaces the synthetic
// one. Its frames are stamped on the host's monotonic clock; the device's samples are put on that
// clock by StageLinkDriver (host ns = device µs · 1000 + an offset fixed at the session's first
// frame: its receipt time minus its device time). So a frame and the ticks around it share one time
// base, late by the first frame's transport latency (tens of µs on a pty or UDP, up to a USB frame)
// and apart by the device crystal's drift against the PC's (50 ppm: 3 ms per minute of run).
// Thread: built on the caller's thread; the run's / calibration's threads use bench().

#include <memory>
#include <string>

#include "mtp/base/Result.h"
#include "mtp/hw/Bench.h"
#include "mtp/hw/StageLinkDriver.h"
#include "mtp/io/Setup.h"
#include "mtp/runtime/RunConfig.h"
#include "mtp/sim/SimulatedBench.h"

namespace mtp {

/// StageLink stage + device clock + simulated LCD and camera seeing the encoders.
class StageLinkBench {
 public:
  /// The stage a run or a calibration uses: `override` (a CLI's --stage) when not empty, else the
  /// profile's hardware.stage; "" = the simulated stage.
  static std::string stageSpec(const Setup& setup, const std::string& override);

  /// Over a connected driver (not null): the LCD shows `layout`, the camera has the optics of
  /// `truth` (its M⁻¹, V, camera rotation, target offset; its plant is not used).
  static std::unique_ptr<StageLinkBench> over(std::shared_ptr<StageLinkDriver> driver, const Setup& setup,
                                              const SimulationTruth& truth, const TargetLayout& layout);
  /// A run's bench over `driver`: the run's truth (RunBench: runSimulationTruth) and target layout.
  /// Errors: RuntimeErrc::StagePeriod when the device's control period is not the run's (naming both),
  /// "bad_config" for a run with geometric errors (the encoders cannot see them).
  static Result<std::unique_ptr<StageLinkBench>> forRun(std::shared_ptr<StageLinkDriver> driver, const Setup& setup,
                                                        const RunConfig& config);
  /// Opens `spec` (errors of StageLinkDriver::open) and builds forRun().
  static Result<std::unique_ptr<StageLinkBench>> openForRun(const std::string& spec, const Setup& setup,
                                                            const RunConfig& config);

  /// A hardware camera (not null) instead of the synthetic one, for every later bench(); the LCD
  /// stays the target sink.
  void attachCamera(std::unique_ptr<Camera> camera) { hardwareCamera_ = std::move(camera); }
  bool hasHardwareCamera() const { return hardwareCamera_ != nullptr; }
  Bench bench();
  StageLinkDriver& driver() { return *driver_; }
  const std::shared_ptr<StageLinkDriver>& sharedDriver() const { return driver_; }
  /// The simulated LCD and optics (its stage is not the one that moves).
  SimulatedBench& simulation() { return *sim_; }

 private:
  StageLinkBench() = default;
  std::unique_ptr<SimulatedBench> sim_;
  std::shared_ptr<StageLinkDriver> driver_;
  std::unique_ptr<SimulatedCamera> camera_;
  std::unique_ptr<Camera> hardwareCamera_;
};

}  // namespace mtp
