#pragma once
// Error codes of the workbench GUI (DESIGN.md "Errors"). Each value's stable snake_case name
// is what JSON output and logs carry (Error::name()); the message says the rest.

#include "mtp/base/ErrorCode.h"

namespace mtp {

/// Error codes of the workbench GUI.
enum class WorkbenchErrc {
  CameraConnecting = 1,
  EStopLatched,
  JogRefused,
  JogTravel,
  NoProfileFile,
  NoSession,
  ProfileLoad,
  ProfileSave,
  ReportFormat,
  ReportInput,
  ReportWrite,
  RunActive,
  RunFile,
  RunFileEmpty,
  StageConnecting,
  StageHeld,
  StageLink,
};

template <>
struct ErrcTable<WorkbenchErrc> {
  static constexpr const char* kArea = "workbench";
  static constexpr ErrcName<WorkbenchErrc> kNames[] = {
      {WorkbenchErrc::CameraConnecting, "camera_connecting"},
      {WorkbenchErrc::EStopLatched, "e_stop_latched"},
      {WorkbenchErrc::JogRefused, "jog_refused"},
      {WorkbenchErrc::JogTravel, "jog_travel"},
      {WorkbenchErrc::NoProfileFile, "no_profile_file"},
      {WorkbenchErrc::NoSession, "no_session"},
      {WorkbenchErrc::ProfileLoad, "profile_load"},
      {WorkbenchErrc::ProfileSave, "profile_save"},
      {WorkbenchErrc::ReportFormat, "report_format"},
      {WorkbenchErrc::ReportInput, "report_input"},
      {WorkbenchErrc::ReportWrite, "report_write"},
      {WorkbenchErrc::RunActive, "run_active"},
      {WorkbenchErrc::RunFile, "run_file"},
      {WorkbenchErrc::RunFileEmpty, "run_file_empty"},
      {WorkbenchErrc::StageConnecting, "stage_connecting"},
      {WorkbenchErrc::StageHeld, "stage_held"},
      {WorkbenchErrc::StageLink, "stage_link"},
  };
};

static_assert(errcTableIsValid<WorkbenchErrc>());

}  // namespace mtp
