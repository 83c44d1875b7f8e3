#pragma once
// Error codes of the controllers and the Smith predictor (DESIGN.md "Errors"). Each value's stable snake_case name
// is what JSON output and logs carry (Error::name()); the message says the rest.

#include "mtp/base/ErrorCode.h"

namespace mtp {

/// Error codes of the controllers and the Smith predictor.
enum class ControlErrc {
  BadLeadLag = 1,
  BadMeasurement,
  BadPid,
  ExposureInFuture,
  ExposureTooOld,
  NoHistory,
};

template <>
struct ErrcTable<ControlErrc> {
  static constexpr const char* kArea = "control";
  static constexpr ErrcName<ControlErrc> kNames[] = {
      {ControlErrc::BadLeadLag, "bad_lead_lag"},
      {ControlErrc::BadMeasurement, "bad_measurement"},
      {ControlErrc::BadPid, "bad_pid"},
      {ControlErrc::ExposureInFuture, "exposure_in_future"},
      {ControlErrc::ExposureTooOld, "exposure_too_old"},
      {ControlErrc::NoHistory, "no_history"},
  };
};

static_assert(errcTableIsValid<ControlErrc>());

}  // namespace mtp
