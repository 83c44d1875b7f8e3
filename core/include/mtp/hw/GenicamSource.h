#pragma once
// The part of an `aravis:` camera source string after the prefix: the camera, then optional
// settings as a query, so that a profile's "hardware.camera", the Camera dialog and `--camera`
// carry them in one string:
//   aravis:ADDRESS[?key=value&key=value…]
//   ADDRESS  IPv4 address (GigE Vision, opened directly), serial number or Aravis device id
//   pixel_format=Mono8|Mono10|Mono12|Mono16   roi=X,Y,W,H   exposure_us=E   gain=G   fps=F
//   trigger=free|software|LINE (e.g. Line0)    packet_size=BYTES   socket_buffer=BYTES
//   resend=0|1   packet_socket=0|1   timestamp=start|end (what the camera's timestamp marks)   readout_us=R
//   timeout_s=T   buffers=N   fake=0|1 (also ask Aravis' in-process Fake camera: no hardware)
//   newest=0|1 (capture the newest complete frame, passing over older queued ones; unset, the
//   opener decides: openCamera, for the loop and the previews, takes the newest; mtp grab records
//   every frame in order)
// Syntax only: nothing is opened, no Aravis needed.

#include <optional>
#include <string>

#include "mtp/base/Result.h"
#include "mtp/hw/AravisCamera.h"

namespace mtp {

/// A parsed `aravis:` source.
struct GenicamSource {
  std::string address;
  AravisCameraSettings settings;
  std::optional<bool> newest;  ///< newest=0|1 as given (also in settings.newestFrame); unset: not given
};

/// Parses `text` (the source without "aravis:"); error HwErrc::CameraSource naming the key or value.
Result<GenicamSource> parseGenicamSource(const std::string& text);

/// The text parseGenicamSource() reads back as `source` (without "aravis:"): the address, then the
/// settings that differ from AravisCameraSettings' defaults, in the order of the list above.
std::string formatGenicamSource(const GenicamSource& source);

}  // namespace mtp
