#include "mtp/calib/CalibrationFactory.h"

#include "mtp/calib/CameraTargetCheck.h"
#include "mtp/calib/CoaxialCheck.h"
#include "mtp/calib/FrictionCalibration.h"
#include "mtp/calib/MagnificationCalibration.h"
#include "mtp/calib/SysidCalibration.h"

namespace mtp {

std::vector<std::string> calibrationKinds() {
  return {"camera_target", "magnification", "friction", "sysid", "coaxial"};
}

std::unique_ptr<CalibrationProcedure> makeCalibration(const std::string& kind, CalibrationRig& rig,
                                                      const CalibrationSettings& s) {
  if (kind == "camera_target") return std::make_unique<CameraTargetCheck>(rig);
  if (kind == "magnification") {
    MagnificationOptions o;
    if (s.frames > 0) o.frames = s.frames;
    o.crossCheck = s.crossCheck;
    return std::make_unique<MagnificationCalibration>(rig, o);
  }
  if (kind == "friction") {
    FrictionOptions o;
    if (s.repeats > 0) o.repeats = s.repeats;
    return std::make_unique<FrictionCalibration>(rig, o);
  }
  if (kind == "sysid") {
    SysidOptions o;
    o.axis = s.axis;
    if (s.chirpScale > 0)
      for (ChirpSegment& seg : o.chirp.segments) seg.durationS *= s.chirpScale;
    return std::make_unique<SysidCalibration>(rig, o);
  }
  if (kind == "coaxial") {
    CoaxialOptions o;
    if (s.angles > 0) o.angles = s.angles;
    return std::make_unique<CoaxialCheck>(rig, o);
  }
  return nullptr;
}

}  // namespace mtp
