#pragma once
// Error codes of the simulated bench (DESIGN.md "Errors"). Each value's stable snake_case name
// is what JSON output and logs carry (Error::name()); the message says the rest.

#include "mtp/base/ErrorCode.h"

namespace mtp {

/// Error codes of the simulated bench.
enum class SimErrc {
  CameraNoTarget = 1,
};

template <>
struct ErrcTable<SimErrc> {
  static constexpr const char* kArea = "sim";
  static constexpr ErrcName<SimErrc> kNames[] = {
      {SimErrc::CameraNoTarget, "camera_no_target"},
  };
};

static_assert(errcTableIsValid<SimErrc>());

}  // namespace mtp
