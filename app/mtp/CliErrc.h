#pragma once
// Error codes of the `mtp` command line (DESIGN.md "Errors"). Each value's stable snake_case name
// is what JSON output and logs carry (Error::name()); the message says the rest.

#include "mtp/base/ErrorCode.h"

namespace mtp {

/// Error codes of the `mtp` command line.
enum class CliErrc {
  CameraTransport = 1,
  EmulatorOpen,
};

template <>
struct ErrcTable<CliErrc> {
  static constexpr const char* kArea = "cli";
  static constexpr ErrcName<CliErrc> kNames[] = {
      {CliErrc::CameraTransport, "camera_transport"},
      {CliErrc::EmulatorOpen, "emulator_open"},
  };
};

static_assert(errcTableIsValid<CliErrc>());

}  // namespace mtp
