#pragma once
// Error codes of path loading, path limits and jog profiles (DESIGN.md "Errors"). Each value's stable snake_case name
// is what JSON output and logs carry (Error::name()); the message says the rest.

#include "mtp/base/ErrorCode.h"

namespace mtp {

/// Error codes of path loading, path limits and jog profiles.
enum class CommandErrc {
  BadJog = 1,
  Gcode,
  PathCsv,
  PathFile,
  PathLimits,
  UnknownPath,
};

template <>
struct ErrcTable<CommandErrc> {
  static constexpr const char* kArea = "command";
  static constexpr ErrcName<CommandErrc> kNames[] = {
      {CommandErrc::BadJog, "bad_jog"},         {CommandErrc::Gcode, "gcode"},
      {CommandErrc::PathCsv, "path_csv"},       {CommandErrc::PathFile, "path_file"},
      {CommandErrc::PathLimits, "path_limits"}, {CommandErrc::UnknownPath, "unknown_path"},
  };
};

static_assert(errcTableIsValid<CommandErrc>());

}  // namespace mtp
