#pragma once
// The optical setup (DESIGN.md "Contracts": camera, lcd, optics, target) as read from a setup or
// profile JSON. Unknown keys are kept in `document` and written back unchanged. Besides the
// DESIGN.md contract keys, "target.offset_code" sets the embedded offset code's layout
// (OffsetCodeLayout: enabled, x/y_start_dx/dy, x/y_word_bits, step_um, intensity; Table 6.1).

#include <filesystem>
#include <nlohmann/json.hpp>

#include "mtp/optics/CameraModel.h"
#include "mtp/target/LcdGeometry.h"
#include "mtp/target/TargetLayout.h"

namespace mtp {

/// Camera, LCD, optics and target layout of one optical set-up.
struct Setup {
  CameraModel camera;
  LcdGeometry lcd;
  TargetLayout target;
  /// The whole document as read (other sections, unknown keys); toJson() merges into it.
  nlohmann::json document = nlohmann::json::object();
};

/// Parses and validates a setup/profile document; throws ConfigError naming the key.
Setup parseSetup(const nlohmann::json& doc);
/// Reads a setup/profile file; throws ConfigError (key "" for unreadable or malformed files).
Setup loadSetup(const std::filesystem::path& file);
/// The document with the known sections written from `setup` (unknown keys preserved).
nlohmann::json toJson(const Setup& setup);
/// The default setup: 640×480 camera with 5.6 µm pixels, 294 µm LCD, M⁻¹ = 7.6641, cross-hairs.
Setup defaultSetup();

}  // namespace mtp
