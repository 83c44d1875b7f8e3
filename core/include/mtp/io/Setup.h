#pragma once
// A profile as typed values: the optical setup (DESIGN.md "Contracts": camera, lcd, optics,
// target), the stage, controller and safety sections (ProfileSections.h), the hardware section
// (ProfileHardware.h) and the calibration records (ProfileCalibration.h). io/ProfileCodec is the
// only translation between this and JSON: every reader uses these fields, none reads JSON keys.
// Unknown keys are kept in the codec's copy of the document as read and written back by toJson(). Besides the DESIGN.md
// contract keys, "target.offset_code" sets the embedded offset code's layout (OffsetCodeLayout: enabled,
// x/y_start_dx/dy, x/y_word_bits, step_um, intensity; Table 6.1).

#include <filesystem>
#include <nlohmann/json.hpp>

#include "mtp/io/ProfileCalibration.h"
#include "mtp/io/ProfileHardware.h"
#include "mtp/io/ProfileSections.h"
#include "mtp/optics/CameraModel.h"
#include "mtp/target/LcdGeometry.h"
#include "mtp/target/TargetLayout.h"

namespace mtp {

/// One profile: camera, LCD, optics and target layout of the optical set-up, and the stage,
/// controller, safety, hardware and calibration sections.
struct Setup {
  CameraModel camera;  ///< camera.* and optics.inv_magnification
  LcdGeometry lcd;
  TargetLayout target;
  StageSection stage;
  ControllerSection controller;
  SafetySection safety;
  HardwareConfig hardware;
  ProfileCalibrations calibrations;

  /// The document as decoded (migrated), kept by ProfileCodec for writing unknown keys back. Only
  /// io/ reads it; everything else uses the typed fields (a value member, so that Setup stays an
  /// aggregate that copies and compares).
  nlohmann::json document = nlohmann::json::object();
};

/// Migrates, parses and validates a setup/profile document (ProfileCodec::decode); throws
/// ConfigError naming the key.
Setup parseSetup(const nlohmann::json& doc);
/// Reads a setup/profile file (ProfileCodec::load); throws ConfigError naming the file and the key
/// (key "" for unreadable or malformed files).
Setup loadSetup(const std::filesystem::path& file);
/// The profile as JSON (ProfileCodec::encode: known keys from `setup`, unknown keys preserved).
nlohmann::json toJson(const Setup& setup);
/// The default setup: 640×480 camera with 5.6 µm pixels, 294 µm LCD, M⁻¹ = 7.6641, cross-hairs,
/// no run sections, no calibrations.
Setup defaultSetup();

}  // namespace mtp
