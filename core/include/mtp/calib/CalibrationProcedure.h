#pragma once
// A calibration procedure as a steppable state machine, run the same way headless (CLI, tests)
// and by the wizards (on a worker thread): preflight() before any motion, start(), then step()
// until it reports done; abort() at any time leaves the hardware safe (drive 0). One unit of
// work per step (a frame, a control period, a block of chirp samples), so cancellation and
// progress are fine-grained. Thread: all calls from one thread (the worker that owns the rig);
// the runner's stop request comes through a std::stop_token.

#include <string>
#include <vector>

#include "mtp/base/Result.h"
#include "mtp/calib/CalibrationReport.h"

namespace mtp {

/// A calibration procedure (see the file comment).
class CalibrationProcedure {
 public:
  virtual ~CalibrationProcedure() = default;
  /// Stable name: "magnification", "friction", "sysid", "camera_target", "coaxial".
  virtual std::string kind() const = 0;
  /// Title for people ("Optical magnification").
  virtual std::string title() const = 0;
  /// Checks before any motion (target visible, travel free, e-stop reset). May capture a frame,
  /// never moves the stage.
  virtual std::vector<PreflightCheck> preflight() = 0;
  /// Resets the procedure's state for a (re)run. No motion yet.
  virtual Status start() = 0;
  /// One unit of work; true when the procedure has finished (report() is then valid).
  virtual Result<bool> step() = 0;
  /// Fraction done, [0, 1].
  virtual double progress() const = 0;
  /// What it is doing now ("frame 12 / 50", "ramp x+ 3/5").
  virtual std::string phase() const = 0;
  /// Stops all motion (drive 0); the procedure must be start()ed again afterwards.
  virtual void abort() = 0;
  /// The result once step() returned true. Error CalibErrc::NotFinished before.
  virtual Result<CalibrationReport> report() const = 0;
};

}  // namespace mtp
