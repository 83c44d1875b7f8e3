#pragma once
// Error codes of the calibration procedures and their results (DESIGN.md "Errors"). Each value's stable snake_case name
// is what JSON output and logs carry (Error::name()); the message says the rest.

#include "mtp/base/ErrorCode.h"

namespace mtp {

/// Error codes of the calibration procedures and their results.
enum class CalibErrc {
  BadOptions = 1,
  BadPoints,
  BadVoltage,
  CalibrationKind,
  CalibrationResult,
  CalibrationTolerance,
  Cancelled,
  CrossCheckFailed,
  DriveFault,
  Estop,
  MoveTimeout,
  NoCamera,
  NoMotion,
  NoStage,
  NoTargetSink,
  NotFinished,
  NotStarted,
  NothingToSave,
  PreflightFailed,
  RunFileClosed,
  StepLimit,
  TargetLost,
  TooFewFrames,
  TooManyFailedFrames,
  TravelExceeded,
  Unsupported,
  VisionLost,
};

template <>
struct ErrcTable<CalibErrc> {
  static constexpr const char* kArea = "calib";
  static constexpr ErrcName<CalibErrc> kNames[] = {
      {CalibErrc::BadOptions, "bad_options"},
      {CalibErrc::BadPoints, "bad_points"},
      {CalibErrc::BadVoltage, "bad_voltage"},
      {CalibErrc::CalibrationKind, "calibration_kind"},
      {CalibErrc::CalibrationResult, "calibration_result"},
      {CalibErrc::CalibrationTolerance, "calibration_tolerance"},
      {CalibErrc::Cancelled, "cancelled"},
      {CalibErrc::CrossCheckFailed, "cross_check_failed"},
      {CalibErrc::DriveFault, "drive_fault"},
      {CalibErrc::Estop, "estop"},
      {CalibErrc::MoveTimeout, "move_timeout"},
      {CalibErrc::NoCamera, "no_camera"},
      {CalibErrc::NoMotion, "no_motion"},
      {CalibErrc::NoStage, "no_stage"},
      {CalibErrc::NoTargetSink, "no_target_sink"},
      {CalibErrc::NotFinished, "not_finished"},
      {CalibErrc::NotStarted, "not_started"},
      {CalibErrc::NothingToSave, "nothing_to_save"},
      {CalibErrc::PreflightFailed, "preflight_failed"},
      {CalibErrc::RunFileClosed, "run_file_closed"},
      {CalibErrc::StepLimit, "step_limit"},
      {CalibErrc::TargetLost, "target_lost"},
      {CalibErrc::TooFewFrames, "too_few_frames"},
      {CalibErrc::TooManyFailedFrames, "too_many_failed_frames"},
      {CalibErrc::TravelExceeded, "travel_exceeded"},
      {CalibErrc::Unsupported, "unsupported"},
      {CalibErrc::VisionLost, "vision_lost"},
  };
};

static_assert(errcTableIsValid<CalibErrc>());

}  // namespace mtp
