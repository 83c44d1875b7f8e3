#pragma once
// A GigE Vision camera in this process, built on Aravis' ArvGvFakeCamera: it answers GVCP on
// ADDRESS:3956 (and GigE discovery on that interface) and streams the frames of a FakeFrameSource
// over GVSP, stamped on the source's own device clock, losing the frames the source draws
// (whole frames, or packets of them). For `mtp fake-camera`, the loopback integration tests and
// the closed loop over GigE. Aravis stays inside (no Aravis type here).
//
// Threads: Aravis' camera thread serves; the object only starts and stops it.

#include <memory>
#include <string>

#include "mtp/base/Result.h"

namespace mtp {

class FakeFrameSource;

/// A fake GigE Vision camera serving a FakeFrameSource (see the file comment).
class AravisFakeCamera {
 public:
  struct Options {
    double frameRateHz = 60;
    double exposureUs = 1000;
    std::string serial = "MTP0001";
  };
  /// Listens on `listenAddress` (an IPv4 address of a local interface, or its name, e.g. "lo").
  /// Error HwErrc::CameraOpen naming it when Aravis cannot listen there (no such interface, port
  /// 3956 taken). `source` must outlive the camera.
  static Result<std::unique_ptr<AravisFakeCamera>> start(const std::string& listenAddress, FakeFrameSource& source,
                                                         const Options& options);
  ~AravisFakeCamera();  ///< Stops serving.
  AravisFakeCamera(const AravisFakeCamera&) = delete;
  AravisFakeCamera& operator=(const AravisFakeCamera&) = delete;

  const std::string& listenAddress() const;
  /// Frames filled so far (whether then lost or not).
  std::uint64_t framesServed() const;

 private:
  struct Impl;
  explicit AravisFakeCamera(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace mtp
