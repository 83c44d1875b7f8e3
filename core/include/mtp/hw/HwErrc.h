#pragma once
// Error codes of the hardware drivers: cameras and StageLink stage drives (DESIGN.md "Errors"). Each value's stable
// snake_case name is what JSON output and logs carry (Error::name()); the message says the rest.

#include "mtp/base/ErrorCode.h"

namespace mtp {

/// Error codes of the hardware drivers: cameras and StageLink stage drives.
enum class HwErrc {
  BadConfig = 1,
  BadDrive,
  CameraConfig,
  CameraEnd,
  CameraFormat,
  CameraOpen,
  CameraRead,
  CameraSource,
  CameraTimeout,
  CameraTrigger,
  Io,
  StageBusy,
  StageInfo,
  StageLinkClosed,
  StageLinkSend,
  StageNoAnswer,
  StageNotSerial,
  StageOpen,
  StageSpec,
  StageVersion,
};

template <>
struct ErrcTable<HwErrc> {
  static constexpr const char* kArea = "hw";
  static constexpr ErrcName<HwErrc> kNames[] = {
      {HwErrc::BadConfig, "bad_config"},
      {HwErrc::BadDrive, "bad_drive"},
      {HwErrc::CameraConfig, "camera_config"},
      {HwErrc::CameraEnd, "camera_end"},
      {HwErrc::CameraFormat, "camera_format"},
      {HwErrc::CameraOpen, "camera_open"},
      {HwErrc::CameraRead, "camera_read"},
      {HwErrc::CameraSource, "camera_source"},
      {HwErrc::CameraTimeout, "camera_timeout"},
      {HwErrc::CameraTrigger, "camera_trigger"},
      {HwErrc::Io, "io"},
      {HwErrc::StageBusy, "stage_busy"},
      {HwErrc::StageInfo, "stage_info"},
      {HwErrc::StageLinkClosed, "stage_link_closed"},
      {HwErrc::StageLinkSend, "stage_link_send"},
      {HwErrc::StageNoAnswer, "stage_no_answer"},
      {HwErrc::StageNotSerial, "stage_not_serial"},
      {HwErrc::StageOpen, "stage_open"},
      {HwErrc::StageSpec, "stage_spec"},
      {HwErrc::StageVersion, "stage_version"},
  };
};

static_assert(errcTableIsValid<HwErrc>());

}  // namespace mtp
