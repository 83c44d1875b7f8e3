#pragma once
// Reads the run-related sections of a profile into a RunConfig (configuration boundary: throws
// ConfigError naming the dotted key). All keys optional; absent keys keep RunConfig's defaults.
//   "controller": {"saturation_v", "encoder_aided_model",
//                  "x"|"y"|"theta": {"kp", "ti_s", "td_s", "derivative_filter_s", "integral_reset_um",
//                                     "lead_s", "lag_s", "velocity_feedforward"}}
//   "safety": {"following_error_um", "vision_loss_s", "travel_x_um", "travel_y_um",
//              "max_speed_um_s", "max_accel_um_s2"}

#include "mtp/io/Setup.h"
#include "mtp/runtime/RunConfig.h"

namespace mtp {

/// `base` with the profile's "controller" and "safety" sections applied.
RunConfig applyProfile(const Setup& setup, RunConfig base = {});

}  // namespace mtp
