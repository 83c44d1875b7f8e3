#pragma once
// What a fake GenICam camera (AravisFakeCamera over GigE Vision, or Aravis' in-process Fake
// interface) serves: a cycle of frames of one size and pixel format, or frames rendered at each
// exposure by a Renderer (the closed loop over GigE: the simulated bench's camera pulls the
// stage's pose at the mid-exposure time); a device clock of its own, and the transport losses it
// simulates. No Aravis here: the Aravis side copies frameAt(n, t) into its buffers and stamps them
// with deviceNs().
//
// Device clock: d(t) = d0 + (t − t0)·(1 + ρ), t the host monotonic time, ρ = driftPpm·10⁻⁶, t0 the
// time of construction (eq. FF-1). The exposure of a frame filled at host time t ended at t; its
// timestamp marks the exposure start, d(t − E), and its true mid-exposure time is t − E/2.
//
// Threads: frame() and deviceNs() are const and safe from any thread; frameAt(), drawFate() and
// record() are called by the one camera thread (the Renderer runs there).

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "mtp/base/Result.h"

namespace mtp {

/// Frames, clock and losses of a fake camera (see the file comment).
class FakeFrameSource {
 public:
  struct Options {
    double driftPpm = 0;                             ///< ρ of eq. FF-1, ppm
    double lostRatio = 0;                            ///< fraction of frames damaged in transport (lost or incomplete)
    std::uint64_t seed = 1;                          ///< for the losses
    std::int64_t deviceStartNs = 1'000'000'000'000;  ///< d0 of eq. FF-1
  };
  /// What happens to one frame in transport.
  enum class Fate { Delivered, Lost, Incomplete };

  /// Frames (all CV_8UC1, or all CV_16UC1), served in order and cycled; `pixelFormat` is Mono8
  /// for 8-bit frames, Mono10/12/16 for 16-bit ones (values must fit the bits). Error
  /// HwErrc::CameraFormat naming the problem.
  static Result<std::unique_ptr<FakeFrameSource>> fromFrames(std::vector<cv::Mat> frames,
                                                             const std::string& pixelFormat, const Options& options);
  /// Draws the frame whose exposure is centred at `midExposureNs` (host monotonic) into `out`
  /// (allocated: height × width, CV_8UC1 for Mono8, CV_16UC1 otherwise). Camera thread; it may
  /// wait (bounded) for what it draws to exist. A frame it cannot draw it leaves black.
  using Renderer = std::function<void(std::int64_t midExposureNs, cv::Mat& out)>;
  /// Frames of `width` × `height` drawn by `render` at each exposure. Error "camera_format"
  /// naming the problem (size, format, no renderer).
  static Result<std::unique_ptr<FakeFrameSource>> rendered(int width, int height, const std::string& pixelFormat,
                                                           Renderer render, const Options& options);
  /// The images of `folder` (PNG, TIFF, PGM; sorted by name), decoded as stored (8- or 16-bit
  /// mono, bit-exact); 16-bit frames are served as Mono16 unless `pixelFormat` says Mono10/12.
  /// Errors HwErrc::CameraOpen (missing, empty, unreadable, sizes or depths differ), HwErrc::CameraFormat.
  static Result<std::unique_ptr<FakeFrameSource>> fromFolder(const std::filesystem::path& folder,
                                                             const std::string& pixelFormat, const Options& options);

  const std::string& pixelFormat() const { return pixelFormat_; }
  int bits() const { return bits_; }
  int width() const { return frames_.front().cols; }
  int height() const { return frames_.front().rows; }
  std::size_t frameCount() const { return frames_.size(); }
  /// The n-th served frame (n counted from 0 over the whole run) of a cycle; a rendered source's
  /// last drawn frame.
  const cv::Mat& frame(std::uint64_t n) const { return frames_[n % frames_.size()]; }
  /// The n-th served frame, exposed around `midExposureNs` (host monotonic): frame(n), or for a
  /// rendered source a fresh drawing. Camera thread only.
  const cv::Mat& frameAt(std::uint64_t n, std::int64_t midExposureNs);
  bool isRendered() const { return static_cast<bool>(render_); }
  /// Device clock at host monotonic time `hostNs` (eq. FF-1).
  std::int64_t deviceNs(std::int64_t hostNs) const;
  /// The transport fate of the next frame (losses drawn with lostRatio; half lost, half incomplete).
  Fate drawFate();

  /// Writes one JSON line per served frame to `file`: n, frame_id, device_timestamp,
  /// true_mid_exposure_ns (monotonic), fate. Error HwErrc::Io naming the file.
  Result<bool> logTruthTo(const std::filesystem::path& file);
  void record(std::uint64_t n, std::uint64_t frameId, std::int64_t deviceNs, std::int64_t trueMidNs, Fate fate);

 private:
  FakeFrameSource(std::vector<cv::Mat> frames, std::string pixelFormat, int bits, const Options& options);
  std::vector<cv::Mat> frames_;
  std::string pixelFormat_;
  int bits_;
  Options opt_;
  std::int64_t hostStartNs_;
  std::mt19937_64 rng_;
  std::ofstream truth_;
  Renderer render_;
};

}  // namespace mtp
