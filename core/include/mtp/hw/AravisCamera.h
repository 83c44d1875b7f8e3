#pragma once
// A GenICam camera (GigE Vision, USB3 Vision) through Aravis 0.8. Aravis stays inside this
// driver: the header names no Aravis type (built with MTP_HAVE_ARAVIS, CMake option
// MTP_WITH_ARAVIS).
//
// Opening. `address` is an IPv4 address (a GigE Vision camera, opened directly: no discovery
// broadcast), or an Aravis device id / serial number, which Aravis resolves through its USB3
// Vision interface (and the in-process Fake interface when `settings.fakeFrames` is given); a
// GigE camera is named by its address. list() asks every interface, GigE discovery (a
// broadcast) included: only on the user's request. openControl() opens a camera for its features
// only (the Camera dialog): no stream, no acquisition; features() reads them with their limits.
//
// Frames. Mono8, Mono10, Mono12, Mono16 and the packed Mono10p, Mono12p (unpacked to 16-bit
// words, MonoUnpack.h) are taken; grab() returns the frame as sent
// (8- or 16-bit), capture() the estimators' 8-bit input (MonoDepth.h, eq. MD-1). A lost frame
// (a gap in the frame ids), an incomplete or failed one (missing packets, timeout, size
// mismatch) is dropped and counted in statistics(), never handed on.
//
// Time. Each frame's device timestamp goes through a DeviceClockMapping (lower envelope of host
// arrival − device time, drift tracked) to the host monotonic clock; the mid-exposure time follows
// from what the timestamp marks and the exposure time (DeviceClockMapping.h eq. 1–3). The host
// arrival is the stream thread's time of the frame's first packet (Aravis' system timestamp,
// CLOCK_REALTIME, moved to CLOCK_MONOTONIC with the two clocks' offset read at the hand-over).
// The fixed delay L is the exposure (timestamp at its start), the configured readout delay and,
// over GigE, half the shortest GVCP round trip measured at open (the network and both stacks).
//
// Threads: Aravis receives in its own stream thread (at SCHED_FIFO settings.streamPriority when
// permitted); the object is used by one thread.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "mtp/hw/Camera.h"
#include "mtp/hw/DeviceClockMapping.h"
#include "mtp/hw/GenicamFeatures.h"

namespace mtp {

class FakeFrameSource;

/// How the camera starts its exposures.
enum class TriggerMode {
  FreeRun,   ///< at its frame rate
  Software,  ///< one TriggerSoftware command per grab
  Hardware,  ///< on an edge of `triggerLine` (e.g. from the stage drive)
};

/// What to set on the camera at open (unset: the camera's own value).
struct AravisCameraSettings {
  std::string pixelFormat;                             ///< "" keeps the camera's; else Mono8/10/12/16, Mono10p/12p
  std::optional<int> roiX, roiY, roiWidth, roiHeight;  ///< region of interest, px (all four or none)
  std::optional<double> exposureUs;                    ///< exposure time, µs
  std::optional<double> gain;                          ///< analog gain, the camera's unit (dB or raw)
  std::optional<double> frameRateHz;                   ///< free-run frame rate
  TriggerMode trigger = TriggerMode::FreeRun;
  std::string triggerLine = "Line0";     ///< hardware trigger input
  std::optional<int> packetSizeBytes;    ///< GigE packet size (unset: negotiated)
  std::optional<int> socketBufferBytes;  ///< GigE receive socket buffer (unset: 8 frames, 1–64 MiB)
  bool packetResend = true;              ///< ask the camera to resend missing GigE packets
  /// Receive GigE through Aravis' packet socket (a kernel ring, as root): less CPU at high rates,
  /// but the ring hands packets over in blocks, late by up to its block timeout (ms), which the
  /// arrival times then carry. Off: an ordinary UDP socket.
  bool packetSocket = false;
  TimestampMark timestampMarks = TimestampMark::ExposureStart;
  /// Delay from the end of the exposure to the first packet's arrival at the earliest (readout,
  /// wire), ns; with the exposure (when the timestamp marks its start) it is DeviceClockMapping's L.
  std::int64_t readoutDelayNs = 0;
  std::int64_t clockWindowNs = 20'000'000'000;  ///< DeviceClockMapping window
  /// What the configured fixed delay (exposure, readoutDelayNs, transport) may miss of the true one
  /// (e.g. the frame's transmission before Aravis stamps its arrival), ns: it widens the exposure
  /// window of each frame (CameraFrame::exposureHalfWindowNs), not its time stamp.
  std::int64_t timestampMarginNs = 2'000'000;
  double timeoutS = 2.0;  ///< limit on each grab (and on the GVCP exchanges of open), s
  int buffers = 8;        ///< stream buffers
  /// SCHED_FIFO priority of Aravis' stream thread (the one that receives the packets and
  /// completes the buffers), so that a loaded host does not starve it into losing frames: below
  /// the control thread (80) and the drive's reader (79), above the vision thread (50). Refused
  /// without the privilege (streamRealtime() says so; the thread then runs at normal priority);
  /// 0 leaves the thread at normal priority.
  int streamPriority = 65;
  /// capture() takes the newest complete frame that arrived, passing over older queued ones (a
  /// closed loop wants the latest exposure, Fig 5.6); off: the next one in order.
  bool newestFrame = false;
  /// Frame-size limits of the estimators (profile vision options: maxPixels, minSidePx).
  long long maxPixels = 50'000'000;
  int minSidePx = 32;
  /// In-process Fake interface (unit tests): frames come from this source, no sockets. Not owned.
  FakeFrameSource* fakeFrames = nullptr;
  /// Also ask Aravis' in-process Fake interface for the camera (Aravis' own test pattern; no
  /// hardware, no sockets): demonstrations and tests of the Camera dialog.
  bool fakeInterface = false;
};

/// One frame as grabbed (status "ok"), or the record of a dropped one.
struct AravisFrame {
  std::string status;  ///< "ok", "missing_packets", "timeout", "size_mismatch", "aborted", "failed"
  cv::Mat raw;         ///< as sent: CV_8UC1 (Mono8) or CV_16UC1 (Mono10/12/16); empty unless ok
  int bits = 8;        ///< significant bits of `raw`
  std::uint64_t frameId = 0;
  std::uint64_t lostBefore = 0;  ///< frame ids skipped since the previous frame (lost in transport)
  bool late = false;             ///< an older frame completing late, counted lost before (now failed)
  std::int64_t deviceTimestampNs = 0;
  std::int64_t hostArrivalNs = 0;     ///< monotonic
  std::int64_t midExposureNs = 0;     ///< monotonic (0 unless ok)
  std::int64_t timestampErrorNs = 0;  ///< DeviceClockMapping's estimate
};

/// Stream statistics since open.
struct AravisStreamStats {
  std::uint64_t completed = 0;       ///< frames handed on
  std::uint64_t failed = 0;          ///< frames received incomplete or with an error status
  std::uint64_t lost = 0;            ///< frames never seen (frame-id gaps), lost in transport
  std::uint64_t unbuffered = 0;      ///< frames never seen because no stream buffer was free (the
                                     ///< host did not take frames: Aravis counted underruns)
  std::uint64_t missingPackets = 0;  ///< GigE packets missing (Aravis)
  std::uint64_t resentPackets = 0;   ///< GigE packets resent on request (Aravis)
  std::uint64_t underruns = 0;       ///< Aravis' underruns: packets that found no free buffer
  std::uint64_t timeouts = 0;        ///< grabs that got no frame within timeoutS
  std::uint64_t skipped = 0;         ///< complete frames capture() passed over for a newer one (newestFrame)
};

/// One camera as found by list().
struct AravisDeviceInfo {
  std::string id, vendor, model, serial, address, protocol;  ///< protocol: "GigEVision", "USB3Vision", "Fake"
};

/// Which of Aravis' interfaces list() asks.
struct GenicamSearch {
  bool gigeVision = true;  ///< GigE Vision discovery: a broadcast on every network interface
  bool usb3Vision = true;  ///< the USB bus
  bool fake = false;       ///< Aravis' in-process Fake camera (a test pattern, no hardware, no sockets)
};

/// A GenICam camera through Aravis (see the file comment).
class AravisCamera final : public Camera {
 public:
  /// Opens and configures `address` and starts the acquisition. Errors naming the source:
  /// HwErrc::CameraOpen (no such camera, no answer), HwErrc::CameraFormat (pixel format not taken, frame
  /// outside the estimators' size limits), HwErrc::CameraConfig (a setting the camera refuses).
  static Result<std::unique_ptr<AravisCamera>> open(const std::string& address,
                                                    const AravisCameraSettings& settings = {});
  /// Opens and configures `address` as open() does, without a stream or an acquisition: for
  /// features() (the Camera dialog). grab() and capture() refuse ("camera_config"). The pixel
  /// format and frame size are not checked against the estimators' limits here.
  static Result<std::unique_ptr<AravisCamera>> openControl(const std::string& address,
                                                           const AravisCameraSettings& settings = {});
  /// Every camera the interfaces of `search` find (GigE discovery broadcasts on every interface).
  static std::vector<AravisDeviceInfo> list(const GenicamSearch& search = {});
  ~AravisCamera() override;
  AravisCamera(const AravisCamera&) = delete;
  AravisCamera& operator=(const AravisCamera&) = delete;

  /// The next frame or dropped-frame record (a software trigger is sent first in that mode).
  /// Error HwErrc::CameraTimeout naming the source when nothing arrived within timeoutS.
  Result<AravisFrame> grab();
  /// The next complete frame (with settings.newestFrame the newest one that arrived, older
  /// queued ones passed over and counted in `skipped`; the first capture passes over all that
  /// queued before it), as the estimators' 8-bit input, stamped
  /// with its mid-exposure time; dropped frames are skipped (and counted). `exposureMidNs` is
  /// ignored.
  Result<CameraFrame> capture(std::int64_t exposureMidNs) override;
  std::string describe() const override;

  /// Reads / writes an integer GenICam feature by name ("Width", "GainRaw", …), for the camera
  /// dialog and tests. Error HwErrc::CameraConfig naming the feature and the source.
  Result<long long> integerFeature(const std::string& name) const;
  Result<bool> setIntegerFeature(const std::string& name, long long value);

  /// The camera's identity, and the features of GenicamFeatures.h with their current values and
  /// limits (a feature the camera lacks is `available = false`).
  GenicamFeatures features() const;

  AravisStreamStats statistics() const;
  /// The message of the last grab() / capture() that failed ("" when none did).
  std::string lastError() const;
  const DeviceClockMapping& clockMapping() const;
  /// What the camera runs with: pixel format, region, exposure (µs), frame rate (Hz), gain.
  std::string pixelFormat() const;
  int width() const;
  int height() const;
  double exposureUs() const;
  /// Whether Aravis' stream thread got its SCHED_FIFO priority (settings.streamPriority); false
  /// before the thread started, without the privilege, or with streamPriority 0.
  bool streamRealtime() const;
  /// GigE: half the shortest of 16 GVCP register-read round trips at open, ns (0 otherwise); part
  /// of DeviceClockMapping's fixed delay L with the exposure and readoutDelayNs.
  std::int64_t transportDelayNs() const;

 private:
  struct Impl;
  explicit AravisCamera(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace mtp
