#pragma once
// The camera of `mtp simulate --camera-transport gige`: the run's simulated bench is watched by a
// GigE Vision camera in this process and received over real GVCP/GVSP sockets.
//
// Serving side: an AravisFakeCamera on a local address (127.0.0.1: the loopback interface) whose
// frames are drawn at each exposure (FakeFrameSource::rendered) by a SimulatedCamera of the bench:
// the stage's true pose at the mid-exposure time, interpolated between control periods
// (SimulatedStage::interpolatedTruePoseAt, waited for when the plant has not reached it yet), and
// the target the LCD showed then (pull, as the bench's own camera). Stamped on the fake camera's
// device clock.
// Receiving side: an AravisCamera opened by that address (no discovery), stamping each frame's
// mid-exposure through its DeviceClockMapping, handed to the run (RunSession::attachCamera). So
// the estimator, the timestamps (camera clock → host) and the Smith predictor see the transport.
//
// Lifetime: the bench must outlive the rendering: call stopRendering() before the bench (the run
// session) goes; after it the camera serves black frames. stopServing() takes the camera off the
// network (fault injection: the camera gone mid-run).
// Threads: the fake camera's thread renders; the run's vision thread captures from the camera;
// the other methods from the owner's thread.

#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "mtp/base/Result.h"
#include "mtp/hw/Camera.h"
#include "mtp/io/Setup.h"
#include "mtp/sim/SimulatedBench.h"

namespace mtp::cli {

/// A fake GigE camera rendering a simulated bench, and the AravisCamera receiving it.
class GigeCameraLink {
 public:
  struct Options {
    std::string address = "127.0.0.1";  ///< local interface the fake camera serves on
    double frameRateHz = 60;            ///< the camera's free-run rate
    double exposureUs = 1000;           ///< its exposure time (the frame is drawn at its middle)
    double timeoutS = 1.0;              ///< the receiver's limit on each frame and GVCP exchange, s
    /// The fake sensor's readout: a frame leaves this long after its exposure ended (rendering
    /// included), ns; the receiver's readoutDelayNs, so its clock mapping knows the delay.
    std::int64_t readoutNs = 8'000'000;
    int primeFrames = 30;  ///< frames taken at open, before the run, to form the clock mapping's envelope
    std::uint64_t seed = 1;
  };
  /// True when this build has GenICam support (MTP_WITH_ARAVIS).
  static bool available();
  /// Starts the fake camera on `options.address`, opens it and takes its first primeFrames frames
  /// (the receiver's clock mapping forms on them). Errors: "camera_transport" (no
  /// Aravis in this build), the fake camera's and AravisCamera's "camera_*" naming the source.
  static Result<std::unique_ptr<GigeCameraLink>> open(const Setup& setup, SimulatedBench& bench,
                                                      const Options& options);
  ~GigeCameraLink();
  GigeCameraLink(const GigeCameraLink&) = delete;
  GigeCameraLink& operator=(const GigeCameraLink&) = delete;

  /// The receiving camera (once), for RunSession::attachCamera; statistics() reads it while the
  /// session that owns it lives.
  std::unique_ptr<Camera> takeCamera();
  /// The source string of the receiving camera ("aravis:127.0.0.1").
  std::string source() const;
  /// After it returns no render touches the bench.
  void stopRendering();
  /// Stops the fake camera (it no longer answers GVCP nor streams).
  void stopServing();
  /// {"transport": "gige", "address", "served", "completed", "failed", "lost", "unbuffered", "missing_packets",
  /// "resent_packets", "underruns", "timeouts", "skipped", "stream_realtime", "transport_delay_us", "last_error" (when
  /// a frame failed)}. Call while the camera lives (before the session that owns it is destroyed).
  nlohmann::json statistics() const;

 private:
  GigeCameraLink();
  struct Impl;  // the Aravis parts (none in a build without Aravis)
  std::unique_ptr<Impl> impl_;
};

}  // namespace mtp::cli
