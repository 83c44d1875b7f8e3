#include "GigeCameraLink.h"

#ifdef MTP_HAVE_ARAVIS
#include <pthread.h>
#include <sched.h>

#include <cerrno>
#include <chrono>
#include <ctime>
#include <mutex>
#include <thread>

#include "CliErrc.h"
#include "mtp/hw/AravisCamera.h"
#include "mtp/hw/AravisFakeCamera.h"
#include "mtp/hw/FakeFrameSource.h"
#endif

namespace mtp::cli {

#ifdef MTP_HAVE_ARAVIS
namespace {

std::int64_t monotonicNs() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

void sleepUntil(std::int64_t tNs) {
  const timespec ts{static_cast<time_t>(tNs / 1'000'000'000), static_cast<long>(tNs % 1'000'000'000)};
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

}  // namespace

struct GigeCameraLink::Impl {
  Options options;
  std::unique_ptr<SimulatedCamera> renderer;  // the bench's optics and LCD, posed by the interpolated stage
  std::mutex renderMutex;                     // held by a render; stopRendering() takes it
  bool rendering = true;                      // guarded by renderMutex
  std::unique_ptr<FakeFrameSource> frames;
  std::unique_ptr<AravisFakeCamera> server;
  std::unique_ptr<AravisCamera> owned;  // until takeCamera()
  AravisCamera* receiver = nullptr;
  std::uint64_t servedAtStop = 0;
  static constexpr int kServePriority = 60;
  bool raised = false;  // the fake camera's thread runs at kServePriority (its own thread only)

  // FakeFrameSource::Renderer, on the fake camera's thread (see the header).
  void render(const SimulatedStage& stage, std::int64_t midNs, cv::Mat& out) {
    // The fake camera stands for a device with its own processor: on a loaded host its thread
    // draws, reads out and sends at real-time priority (below the receiver's stream thread, 65,
    // which takes the packets as they come, and the control thread's 80), so that it keeps its
    // frame rate. Refused without the privilege (then frames may be skipped, and counted).
    if (!raised) {
      sched_param rt{};
      rt.sched_priority = kServePriority;
      raised = pthread_setschedparam(pthread_self(), SCHED_FIFO, &rt) == 0;
    }
    renderAt(stage, midNs, out);
  }

  void renderAt(const SimulatedStage& stage, std::int64_t midNs, cv::Mat& out) {
    out.setTo(0);
    {
      std::lock_guard<std::mutex> lock(renderMutex);
      if (!rendering) return;
      // The plant reaches midNs within a control period of the run's clock; a few periods bound
      // the wait (a run that ended no longer advances it).
      const std::int64_t waitEnd = monotonicNs() + 3 * stage.periodNs();
      while (!stage.interpolatedTruePoseAt(midNs) && monotonicNs() < waitEnd)
        std::this_thread::sleep_for(std::chrono::microseconds(100));
      auto f = renderer->capture(midNs);
      if (f.ok() && f->gray.size() == out.size() && f->gray.type() == out.type()) f->gray.copyTo(out);
    }
    // The sensor's readout: the frame leaves a fixed time after the exposure's end, so that the
    // receiver's clock mapping sees a constant delay (its readoutDelayNs), not the render's; a
    // render that takes longer makes the frame late, as a busy camera's would be.
    const auto exposureNs = static_cast<std::int64_t>(options.exposureUs * 1e3);
    sleepUntil(midNs + exposureNs / 2 + options.readoutNs);
  }
};
#else
struct GigeCameraLink::Impl {
  Options options;
};
#endif

GigeCameraLink::GigeCameraLink() : impl_(std::make_unique<Impl>()) {}

bool GigeCameraLink::available() {
#ifdef MTP_HAVE_ARAVIS
  return true;
#else
  return false;
#endif
}

std::string GigeCameraLink::source() const { return "aravis:" + impl_->options.address; }

#ifdef MTP_HAVE_ARAVIS
GigeCameraLink::~GigeCameraLink() {
  stopRendering();
  // The receiver (if still ours) stops its acquisition while the camera still answers.
  impl_->owned.reset();
  impl_->server.reset();
}

Result<std::unique_ptr<GigeCameraLink>> GigeCameraLink::open(const Setup& setup, SimulatedBench& bench,
                                                             const Options& options) {
  std::unique_ptr<GigeCameraLink> link(new GigeCameraLink());
  Impl& m = *link->impl_;
  m.options = options;
  CameraModel cam = setup.camera;
  cam.invMagnification = bench.trueInvMagnification();
  LcdGeometry lcd = setup.lcd;
  lcd.pitchVUm = bench.truePitchVUm();
  const SimulatedStage* stage = &bench.stage();
  m.renderer = std::make_unique<SimulatedCamera>(
      cam, lcd, setup.target.pattern, bench.truth(),
      [stage](std::int64_t t) { return stage->interpolatedTruePoseAt(t).value_or(stage->truePoseAt(t)); }, bench.lcd());
  Impl* impl = &m;
  auto frames = FakeFrameSource::rendered(
      setup.camera.width, setup.camera.height, "Mono8",
      [impl, stage](std::int64_t midNs, cv::Mat& out) { impl->render(*stage, midNs, out); },
      FakeFrameSource::Options{.seed = options.seed});
  if (!frames.ok()) return frames.error();
  m.frames = std::move(frames).value();
  auto server = AravisFakeCamera::start(
      options.address, *m.frames,
      {.frameRateHz = options.frameRateHz, .exposureUs = options.exposureUs, .serial = "MTP-SIM"});
  if (!server.ok()) return server.error();
  m.server = std::move(server).value();
  AravisCameraSettings settings;
  settings.pixelFormat = "Mono8";
  settings.exposureUs = options.exposureUs;
  settings.frameRateHz = options.frameRateHz;
  settings.timeoutS = options.timeoutS;
  settings.readoutDelayNs = options.readoutNs;
  settings.newestFrame = true;
  auto camera = AravisCamera::open(options.address, settings);
  if (!camera.ok()) return camera.error();
  m.owned = std::move(camera).value();
  m.receiver = m.owned.get();
  // A camera streams before the loop starts: the frames of the first half second form the lower
  // envelope of the receiver's clock mapping, so that the run's first frame is stamped by it and
  // not by a single (possibly late) arrival.
  for (int k = 0; k < options.primeFrames; ++k) {
    auto f = m.owned->grab();
    if (!f.ok()) return f.error();
  }
  return link;
}

std::unique_ptr<Camera> GigeCameraLink::takeCamera() { return std::move(impl_->owned); }

void GigeCameraLink::stopRendering() {
  std::lock_guard<std::mutex> lock(impl_->renderMutex);
  impl_->rendering = false;
}

void GigeCameraLink::stopServing() {
  if (!impl_->server) return;
  stopRendering();
  impl_->servedAtStop = impl_->server->framesServed();
  impl_->server.reset();
}

nlohmann::json GigeCameraLink::statistics() const {
  const Impl& m = *impl_;
  nlohmann::json j = {{"transport", "gige"},
                      {"address", m.options.address},
                      {"served", m.server ? m.server->framesServed() : m.servedAtStop}};
  if (m.receiver == nullptr) return j;
  const AravisStreamStats s = m.receiver->statistics();
  j["completed"] = s.completed;
  j["failed"] = s.failed;
  j["lost"] = s.lost;
  j["unbuffered"] = s.unbuffered;
  j["missing_packets"] = s.missingPackets;
  j["resent_packets"] = s.resentPackets;
  j["underruns"] = s.underruns;
  j["timeouts"] = s.timeouts;
  j["skipped"] = s.skipped;
  j["stream_realtime"] = m.receiver->streamRealtime();
  j["transport_delay_us"] = static_cast<double>(m.receiver->transportDelayNs()) * 1e-3;
  if (const std::string e = m.receiver->lastError(); !e.empty()) j["last_error"] = e;
  return j;
}

#else
GigeCameraLink::~GigeCameraLink() = default;

Result<std::unique_ptr<GigeCameraLink>> GigeCameraLink::open(const Setup&, SimulatedBench&, const Options&) {
  return Error{CliErrc::CameraTransport,
               "this build has no GenICam support (MTP_WITH_ARAVIS=OFF): the GigE camera transport needs Aravis"};
}
std::unique_ptr<Camera> GigeCameraLink::takeCamera() { return nullptr; }
void GigeCameraLink::stopRendering() {}
void GigeCameraLink::stopServing() {}
nlohmann::json GigeCameraLink::statistics() const { return {{"transport", "gige"}}; }
#endif

}  // namespace mtp::cli
