#pragma once
// The only translation between a profile's JSON and its typed form (Setup.h). decode() migrates
// the document (ProfileSchema.h) and validates every key the same way, whoever loads the profile
// (check-setup, simulate, calibrate, stats, the workbench): type, plausible range (named in the
// message), cross-key rules (friction threshold below the saturation, offset-code step below the
// stripe pitch, active calibrations in the history). encode() writes the typed values over the
// document as decoded, so unknown keys survive a round trip and keys the profile did not give are
// not added.
//
// Plausible ranges (beyond them a value is a typo or an attack, not a set-up):
//   camera.width, height 1-20000 px and ≤ 50 Mpx; camera.pixel_um (0, 100]; optics.inv_magnification
//   [1e-3, 1e3]; lcd.pitch_h_um, pitch_v_um (0, 10000]; lcd.columns, rows 1-20000;
//   target.reference_elements within ±1000 LCD pixels; controller gains kp [0, 1000], times
//   [0, 1e3] s; controller.saturation_v (0, 100] V; safety distances [0, 1e6] µm (travel (0, 1e6]),
//   speed (0, 1e6] µm/s, acceleration (0, 1e9] µm/s², vision loss [0, 3600] s;
//   stage.x|y.arx a1 [-3, 0], a2 (0, 1), b0 (0, 1], dt_s [1e-6, 1] s, poles |z| ≤ 1 + 1e-3.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string_view>

#include "mtp/base/Result.h"
#include "mtp/io/ConfigError.h"
#include "mtp/io/ProfileSchema.h"
#include "mtp/io/Setup.h"

namespace mtp {

/// JSON ↔ Setup for profiles.
class ProfileCodec {
 public:
  /// The profile in `doc` (migrated to kProfileSchemaVersion first). Error code IoErrc::BadProfile,
  /// message "KEY: what is wrong".
  static Result<Setup> decode(const nlohmann::json& doc);
  /// As decode(); throws ConfigError naming the key. `migration` (if given) receives what the
  /// schema migration did.
  static Setup decodeOrThrow(nlohmann::json doc, ProfileMigration* migration = nullptr);
  /// The document as decoded with every known key written from `profile` (an absent optional
  /// erases its key), unknown keys kept.
  static nlohmann::json encode(const Setup& profile);

  /// Parses profile text with io/JsonDepthLimit's parseJsonText: depth-limited (kMaxJsonDepth), and
  /// a number JSON cannot hold (1e999) or a syntax error is a ConfigError naming the dotted key
  /// where it happened and `file`.
  static nlohmann::json parseText(std::string_view text, const std::string& file);
  /// Reads and decodes `file`; every ConfigError names the file.
  static Setup load(const std::filesystem::path& file, ProfileMigration* migration = nullptr);
};

}  // namespace mtp
