#pragma once
// Reads the run-related sections of a profile into a RunConfig (configuration boundary: throws
// ConfigError naming the dotted key). All keys optional; absent keys keep RunConfig's defaults.
// The calibrated values reach the loop here: the sysid calibration's stage.x|y.arx become the
// Smith predictor's model Ĝ (RunConfig::model), the friction calibration's
// controller.friction_threshold_v the threshold V_th of its friction-threshold variant
// (§ "Modeling and Operation at Low Speeds", Fig 6.22), which controller.predictor_model =
// "friction_threshold" selects (default: the base config's variant; encoder_aided_model = true
// selects the encoder-aided one, eq. 6.14). A threshold alone does not switch the variant.
//   "controller": {"saturation_v", "encoder_aided_model", "friction_threshold_v" (V, in (0, saturation_v)),
//                  "predictor_model": "linear" | "friction_threshold" | "encoder_aided",
//                  "x"|"y"|"theta": {"kp", "ti_s", "td_s", "derivative_filter_s", "integral_reset_um",
//                                     "lead_s", "lag_s", "velocity_feedforward"}}
//   "stage": {"x"|"y": {"arx": {"a1", "a2", "b0", "dt_s"}}}   (eq. 5.8; 0 < a2 < 1, b0 > 0, dt_s in s)
//   "safety": {"following_error_um", "vision_loss_s", "vision_encoder_um" (µm, 0 = off),
//              "travel_x_um", "travel_y_um", "max_speed_um_s", "max_accel_um_s2"}

#include "mtp/io/Setup.h"
#include "mtp/runtime/RunConfig.h"

namespace mtp {

/// `base` with the profile's "controller", "stage" (motor model) and "safety" sections applied.
RunConfig applyProfile(const Setup& setup, RunConfig base = {});

}  // namespace mtp
