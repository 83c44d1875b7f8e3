#include "mtp/runtime/RunState.h"

namespace mtp {

std::string toString(RunState s) {
  switch (s) {
    case RunState::Idle:
      return "idle";
    case RunState::Running:
      return "running";
    case RunState::Paused:
      return "paused";
    case RunState::Finished:
      return "finished";
    case RunState::Stopped:
      return "stopped";
    case RunState::Faulted:
      return "faulted";
  }
  return "unknown";
}

std::string toString(Fault f) {
  switch (f) {
    case Fault::EStop:
      return "e_stop";
    case Fault::FollowingError:
      return "following_error";
    case Fault::VisionLoss:
      return "vision_loss";
    case Fault::TravelLimit:
      return "travel_limit";
    case Fault::PathLimits:
      return "path_limits";
    case Fault::Hardware:
      return "hardware";
    case Fault::StageLink:
      return "stage_link";
    case Fault::Overrun:
      return "overrun";
    case Fault::VisionEncoderMismatch:
      return "vision_encoder_mismatch";
  }
  return "unknown";
}

}  // namespace mtp
