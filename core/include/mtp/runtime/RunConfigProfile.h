#pragma once
// Maps the run-related sections of a profile (ProfileSections.h, decoded and validated by
// io/ProfileCodec) onto a RunConfig. Keys the profile does not give keep `base`'s values. The
// calibrated values reach the loop here: the sysid calibration's stage.x|y.arx become the Smith
// predictor's model Ĝ (RunConfig::model), the friction calibration's
// controller.friction_threshold_v the threshold V_th of its friction-threshold variant
// (§ "Modeling and Operation at Low Speeds", Fig 6.22), which controller.predictor_model =
// "friction_threshold" selects (default: the base config's variant; encoder_aided_model = true
// selects the encoder-aided one, eq. 6.14). A threshold alone does not switch the variant.
// Does not throw: every value was validated when the profile was decoded.

#include "mtp/io/Setup.h"
#include "mtp/runtime/RunConfig.h"

namespace mtp {

/// `base` with the profile's controller, stage (motor model) and safety sections applied.
RunConfig applyProfile(const Setup& setup, RunConfig base = {});

}  // namespace mtp
