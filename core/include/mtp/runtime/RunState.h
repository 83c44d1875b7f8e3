#pragma once
// State of a run and the named faults that stop one.

#include <string>
#include <vector>

namespace mtp {

/// Lifecycle of a run.
enum class RunState { Idle, Running, Paused, Finished, Stopped, Faulted };

/// Why a run was stopped by the safety layer (each named in the result).
/// VisionEncoderMismatch: the axis position seen through the camera and the encoders disagree (a
/// camera that does not look at this stage's LCD, a slipping coupling).
/// StageLink: the drive's link was lost (no device frame in time) or the device's watchdog fired.
/// Overrun: the control loop missed too many consecutive periods (it cannot keep its rate).
enum class Fault {
  EStop,
  FollowingError,
  VisionLoss,
  TravelLimit,
  PathLimits,
  Hardware,
  VisionEncoderMismatch,
  StageLink,
  Overrun
};
/// Number of Fault values (for fixed tables and bit sets).
inline constexpr int kFaultCount = 9;

/// "idle", "running", ...
std::string toString(RunState s);
/// "e_stop", "following_error", "vision_loss", "travel_limit", "path_limits", "hardware",
/// "vision_encoder_mismatch", "stage_link", "overrun".
std::string toString(Fault f);

}  // namespace mtp
