#pragma once
// On-request access to GenICam cameras for the Camera dialog (and `mtp grab --list`): list the
// cameras Aravis finds, and open one for its features — set the settings of an `aravis:` source
// on it and read back what it runs with, with the camera's own limits. Nothing here runs at
// start-up: listing broadcasts GigE Vision discovery on every interface, so only call it when the
// user asks. Every call blocks for as long as the cameras take to answer (GigE: up to the source's
// timeout_s per exchange): call it off the GUI thread. Thread-safe (AravisCamera serialises
// Aravis' interface state). In a build without Aravis every call fails with "camera_source".

#include <string>
#include <vector>

#include "mtp/base/Result.h"
#include "mtp/hw/AravisCamera.h"
#include "mtp/hw/GenicamFeatures.h"

namespace mtp {

/// True when this build opens GenICam cameras (MTP_WITH_ARAVIS).
bool genicamAvailable();

/// The cameras the interfaces of `search` find (GigE discovery broadcasts on every interface).
Result<std::vector<AravisDeviceInfo>> listGenicamCameras(const GenicamSearch& search = {});

/// The `aravis:` source naming `camera` as found by listGenicamCameras(): a GigE Vision camera by
/// its IPv4 address (opened without discovery), others by their Aravis id; `fake=1` for the Fake
/// interface's.
std::string genicamSourceFor(const AravisDeviceInfo& camera);

/// Opens the camera of `source` ("aravis:ADDRESS[?settings]", GenicamSource.h) for its features,
/// applies the source's settings (none: only reads) and returns what it then runs with. Errors
/// "camera_source" (not an aravis: source, bad settings, no Aravis), "camera_open",
/// "camera_format", "camera_config" naming the source.
Result<GenicamFeatures> genicamFeatures(const std::string& source);

}  // namespace mtp
