// `mtp fake-camera --listen ADDR (--frames DIR | --setup S --pose P) [--fps F] [--lost-ratio R]
// [--clock-drift-ppm D] [--exposure-us E]`: a GigE Vision camera (Aravis' ArvGvFakeCamera) on the
// local interface ADDR serving the frames of DIR (bit-exact, cycled) or frames rendered from a
// setup and a pose (as `mtp render`), stamped on its own clock (drifting by D ppm). It prints one
// JSON line when it listens, serves until SIGINT/SIGTERM (or --duration), then prints a summary.
// --truth FILE logs every served frame's device timestamp and true mid-exposure time (host
// monotonic) for tests. Open it with `mtp grab --camera aravis:ADDR …`.
#include <chrono>
#include <fstream>
#include <thread>

#include "CliSupport.h"
#include "CommandRegistry.h"
#include "SignalStop.h"
#include "mtp/hw/FakeFrameSource.h"
#include "mtp/io/ConfigError.h"
#include "mtp/io/JsonDepthLimit.h"
#include "mtp/io/JsonFields.h"
#ifdef MTP_HAVE_ARAVIS
#include "mtp/hw/AravisFakeCamera.h"
#endif
#include "mtp/optics/SyntheticCamera.h"

namespace mtp::cli {
namespace {

struct FakeOptions {
  std::string listen, frames, setup, pose, pixelFormat, truth;
  double fps = 60, lostRatio = 0, driftPpm = 0, exposureUs = 1000, durationS = 0;
  int renderFrames = 4;
  std::uint64_t seed = 1;
};

#ifdef MTP_HAVE_ARAVIS
// Frames of the pose as `mtp render` draws them (its main keys), one per temporal-noise seed.
std::vector<cv::Mat> renderPose(const FakeOptions& o) {
  Setup s = setupOrDefault(o.setup);
  std::ifstream in(o.pose);
  if (!in) throw ConfigError("", "cannot open pose file '" + o.pose + "'");
  const nlohmann::json doc = parseJsonDepthLimited(in, o.pose);
  const JsonFields p(doc, "");
  TargetShot shot;
  shot.layout = s.target;
  shot.placement.stripeIndex = p.integer("stripe_index");
  shot.placement.rowIndex = p.integer("row_index");
  shot.thetaRad = p.number("theta_rad", 0.0);
  shot.offsetUPx = p.number("offset_u_px", 0.0);
  shot.offsetVPx = p.number("offset_v_px", 0.0);
  const RenderSettings rs = p.boolean("noiseless", false) ? RenderSettings::noiseless() : RenderSettings{};
  SyntheticCamera camera(s.camera, rs);
  std::vector<cv::Mat> out;
  for (int k = 0; k < o.renderFrames; ++k) {
    auto f = camera.renderShot(s.lcd, shot, o.seed + static_cast<std::uint64_t>(k));
    if (!f) throw ConfigError("", f.error().message);
    out.push_back(f->gray.clone());
  }
  return out;
}
#endif

int run(const FakeOptions& o) {
#ifndef MTP_HAVE_ARAVIS
  (void)o;
  throw UsageError("this build has no GenICam support (MTP_WITH_ARAVIS)");
#else
  if ((o.frames.empty()) == (o.pose.empty())) throw UsageError("give either --frames DIR or --setup S --pose P");
  const FakeFrameSource::Options so{.driftPpm = o.driftPpm, .lostRatio = o.lostRatio, .seed = o.seed};
  Result<std::unique_ptr<FakeFrameSource> > src =
      o.frames.empty() ? FakeFrameSource::fromFrames(renderPose(o), o.pixelFormat.empty() ? "Mono8" : o.pixelFormat, so)
                       : FakeFrameSource::fromFolder(o.frames, o.pixelFormat, so);
  if (!src.ok()) throw UsageError(src.error().message);
  if (!o.truth.empty()) {
    checkOutputFile("--truth", o.truth, true, {{"--frames", o.frames}, {"--pose", o.pose}, {"--setup", o.setup}});
    auto t = (*src)->logTruthTo(o.truth);
    if (!t.ok()) throw std::runtime_error(t.error().message);
  }
  SignalStop signals;  // before Aravis starts its threads
  auto cam = AravisFakeCamera::start(o.listen, **src, {.frameRateHz = o.fps, .exposureUs = o.exposureUs});
  if (!cam.ok()) throw std::runtime_error(cam.error().message);
  printJsonLine({{"listening", o.listen},
                 {"source", "aravis:" + o.listen},
                 {"width", (*src)->width()},
                 {"height", (*src)->height()},
                 {"pixel_format", (*src)->pixelFormat()},
                 {"frames", (*src)->frameCount()},
                 {"fps", o.fps}});
  const auto t0 = std::chrono::steady_clock::now();
  while (signals.signal() == 0) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    if (o.durationS > 0 && std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() >= o.durationS)
      break;
  }
  const std::uint64_t served = (*cam)->framesServed();
  cam->reset();
  nlohmann::json summary = {{"ok", true}, {"served", served}};
  if (signals.signal() != 0) summary["stopped_by"] = SignalStop::name(signals.signal());
  printJsonLine(summary);
  return 0;
#endif
}

Runner setup(CLI::App& sub) {
  auto o = std::make_shared<FakeOptions>();
  sub.add_option("--listen", o->listen, "local interface address (or name) to serve on, e.g. 127.0.0.1")->required();
  sub.add_option("--frames", o->frames, "folder of frames to serve (PNG/TIFF/PGM, 8- or 16-bit mono, by name)");
  sub.add_option("--setup", o->setup, "setup/profile JSON for rendered frames (default: the built-in setup)");
  sub.add_option("--pose", o->pose, "POSE.json (as `mtp render`: stripe_index, row_index, theta_rad, offsets)");
  sub.add_option("--pixel-format", o->pixelFormat, "Mono8, Mono10, Mono12 or Mono16 (default: from the frames)");
  sub.add_option("--fps", o->fps, "frame rate, Hz")->check(CLI::Range(0.1, 1000.0));
  sub.add_option("--lost-ratio", o->lostRatio, "fraction of frames damaged in transport (half lost, half incomplete)")
      ->check(CLI::Range(0.0, 1.0));
  sub.add_option("--clock-drift-ppm", o->driftPpm, "the camera clock's rate error against the host's, ppm")
      ->check(CLI::Range(-1e5, 1e5));
  sub.add_option("--exposure-us", o->exposureUs, "exposure time, µs")->check(CLI::Range(10.0, 1e7));
  sub.add_option("--truth", o->truth, "JSON Lines file: each served frame's device timestamp and true mid-exposure");
  sub.add_option("--duration", o->durationS, "stop after this many seconds (default: until SIGINT/SIGTERM)")
      ->check(nonNegativeNumber("s"));
  sub.add_option("--seed", o->seed, "seed of the losses and of rendered frames' noise")->check(seedValidator());
  return [o] { return run(*o); };
}

const bool kRegistered = registerCommand(
    {"fake-camera", "Serve frames as a GigE Vision camera (Aravis fake camera) on a local address", &setup});

}  // namespace
}  // namespace mtp::cli
