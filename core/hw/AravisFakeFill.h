#pragma once
// Internal to the Aravis driver (core/hw): what AravisCamera (in-process Fake interface) and
// AravisFakeCamera (GigE Vision on a socket) share to serve a FakeFrameSource through Aravis'
// ArvFakeCamera: its registers set from the source, and the fill callback that copies the
// source's frames into Aravis' buffers and stamps them on the source's device clock.

#include <arv.h>

#include <atomic>
#include <cstdint>
#include <string>

#include "mtp/base/Result.h"
#include "mtp/hw/FakeFrameSource.h"

namespace mtp::aravis_detail {

/// State of one fake camera's fill callback (owned by the camera object, outlives the camera).
struct FillContext {
  FakeFrameSource* source = nullptr;
  GObject* gvCamera = nullptr;           ///< the ArvGvFakeCamera whose "gvsp-lost-ratio" enacts the losses
  std::atomic<std::uint64_t> served{0};  ///< frames filled so far (written by the camera thread)
};

/// Path of the fake camera's GenICam description: Aravis' own, with Mono10 and Mono12 added to
/// its PixelFormat (written once per process to the temporary folder). Error HwErrc::CameraOpen.
Result<std::string> fakeGenicamFile();

/// Sets `camera`'s sensor, region and pixel format to the source's frames, its frame rate and
/// exposure, and installs the fill callback with `context`.
void serveFromSource(ArvFakeCamera* camera, FillContext* context, double frameRateHz, double exposureUs);

/// The GenICam PFNC code of a Mono8/10/12/16 name; 0 for others.
std::uint32_t monoPixelFormatCode(const std::string& name);

}  // namespace mtp::aravis_detail
