#pragma once
// Error codes of system identification (DESIGN.md "Errors"). Each value's stable snake_case name
// is what JSON output and logs carry (Error::name()); the message says the rest.

#include "mtp/base/ErrorCode.h"

namespace mtp {

/// Error codes of system identification.
enum class SysidErrc {
  BadInput = 1,
  Singular,
};

template <>
struct ErrcTable<SysidErrc> {
  static constexpr const char* kArea = "sysid";
  static constexpr ErrcName<SysidErrc> kNames[] = {
      {SysidErrc::BadInput, "bad_input"},
      {SysidErrc::Singular, "singular"},
  };
};

static_assert(errcTableIsValid<SysidErrc>());

}  // namespace mtp
