#pragma once
// Error codes of frame input and the pose estimators (DESIGN.md "Errors"). Each value's stable snake_case name
// is what JSON output and logs carry (Error::name()); the message says the rest.

#include "mtp/base/ErrorCode.h"

namespace mtp {

/// Error codes of frame input and the pose estimators.
enum class VisionErrc {
  AmbiguousPeriod = 1,
  BadFormat,
  BadLayout,
  BadProfile,
  BadSetup,
  CodeNotFound,
  FitFailed,
  IntersectionOutside,
  LineTooWide,
  NoDots,
  NoTarget,
  OneLine,
  Saturated,
  TooLarge,
  TooSmall,
  Unreadable,
  UnsupportedFormat,
};

template <>
struct ErrcTable<VisionErrc> {
  static constexpr const char* kArea = "vision";
  static constexpr ErrcName<VisionErrc> kNames[] = {
      {VisionErrc::AmbiguousPeriod, "ambiguous_period"},
      {VisionErrc::BadFormat, "bad_format"},
      {VisionErrc::BadLayout, "bad_layout"},
      {VisionErrc::BadProfile, "bad_profile"},
      {VisionErrc::BadSetup, "bad_setup"},
      {VisionErrc::CodeNotFound, "code_not_found"},
      {VisionErrc::FitFailed, "fit_failed"},
      {VisionErrc::IntersectionOutside, "intersection_outside"},
      {VisionErrc::LineTooWide, "line_too_wide"},
      {VisionErrc::NoDots, "no_dots"},
      {VisionErrc::NoTarget, "no_target"},
      {VisionErrc::OneLine, "one_line"},
      {VisionErrc::Saturated, "saturated"},
      {VisionErrc::TooLarge, "too_large"},
      {VisionErrc::TooSmall, "too_small"},
      {VisionErrc::Unreadable, "unreadable"},
      {VisionErrc::UnsupportedFormat, "unsupported_format"},
  };
};

static_assert(errcTableIsValid<VisionErrc>());

}  // namespace mtp
