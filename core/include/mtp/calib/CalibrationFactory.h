#pragma once
// Builds a calibration procedure by kind, with the settings people change (frames, repeats, axis):
// one place for the CLI and the wizards, so both run exactly the same procedure.

#include <memory>
#include <string>
#include <vector>

#include "mtp/calib/CalibrationProcedure.h"
#include "mtp/calib/CalibrationRig.h"

namespace mtp {

/// The settings of every procedure that people commonly change (0 = the procedure's default).
struct CalibrationSettings {
  int frames = 0;          ///< magnification: frames for eq. 4.36 (default 50)
  int repeats = 0;         ///< friction: ramps per axis and direction (default 5)
  int axis = 0;            ///< sysid: 0 = X, 1 = Y
  int angles = 0;          ///< coaxial: camera angles (default 8)
  bool crossCheck = true;  ///< magnification: stepped-target cross-check
  /// sysid: every chirp segment's duration × this, the held-out record's with it (0 or 1: the
  /// dissertation's 30 s chirp; a short excitation for quick checks).
  double chirpScale = 0;
  bool operator==(const CalibrationSettings&) const = default;
};

/// "camera_target", "magnification", "friction", "sysid", "coaxial".
std::vector<std::string> calibrationKinds();
/// The procedure `kind` on `rig`; nullptr for an unknown kind.
std::unique_ptr<CalibrationProcedure> makeCalibration(const std::string& kind, CalibrationRig& rig,
                                                      const CalibrationSettings& settings = {});

}  // namespace mtp
