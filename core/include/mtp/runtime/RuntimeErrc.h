#pragma once
// Error codes of run configuration and run sessions (DESIGN.md "Errors"). Each value's stable snake_case name
// is what JSON output and logs carry (Error::name()); the message says the rest.

#include "mtp/base/ErrorCode.h"

namespace mtp {

/// Error codes of run configuration and run sessions.
enum class RuntimeErrc {
  AlreadyStarted = 1,
  BadConfig,
  CameraNone,
  StagePeriod,
};

template <>
struct ErrcTable<RuntimeErrc> {
  static constexpr const char* kArea = "runtime";
  static constexpr ErrcName<RuntimeErrc> kNames[] = {
      {RuntimeErrc::AlreadyStarted, "already_started"},
      {RuntimeErrc::BadConfig, "bad_config"},
      {RuntimeErrc::CameraNone, "camera_none"},
      {RuntimeErrc::StagePeriod, "stage_period"},
  };
};

static_assert(errcTableIsValid<RuntimeErrc>());

}  // namespace mtp
