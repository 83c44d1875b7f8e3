#pragma once
// Error codes of the synthetic camera and the LCD image (DESIGN.md "Errors"). Each value's stable snake_case name
// is what JSON output and logs carry (Error::name()); the message says the rest.

#include "mtp/base/ErrorCode.h"

namespace mtp {

/// Error codes of the synthetic camera and the LCD image.
enum class OpticsErrc {
  BadLcdImage = 1,
  BadRenderSettings,
};

template <>
struct ErrcTable<OpticsErrc> {
  static constexpr const char* kArea = "optics";
  static constexpr ErrcName<OpticsErrc> kNames[] = {
      {OpticsErrc::BadLcdImage, "bad_lcd_image"},
      {OpticsErrc::BadRenderSettings, "bad_render_settings"},
  };
};

static_assert(errcTableIsValid<OpticsErrc>());

}  // namespace mtp
