// `mtp grab --camera SRC --frames N --out DIR`: records N complete frames from a camera source
// (the profile's "hardware.camera" forms: aravis:…, gst:…, device index, URL, file, folder) as
// DIR/frame_NNNNNN.png — as sent, bit-exact (16-bit PNG for Mono10/12/16 GenICam frames) — and
// DIR/frames.jsonl, one line per frame received or known lost: index, frame_id,
// device_timestamp, host_arrival_ns, mid_exposure_ns (host monotonic), timestamp_error_ns,
// status ("ok", "lost", "missing_packets", "timeout", "size_mismatch", …) and file.
// `mtp grab --list [--interfaces gige,usb3,fake]` lists the GenICam cameras Aravis finds (GigE
// discovery broadcasts; `fake` is Aravis' in-process test camera, which needs no network).
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <vector>

#include "CliSupport.h"
#include "CommandRegistry.h"
#include "SignalStop.h"
#include "mtp/hw/CameraSource.h"
#ifdef MTP_HAVE_ARAVIS
#include "mtp/hw/AravisCamera.h"
#include "mtp/hw/GenicamSource.h"
#endif

namespace mtp::cli {
namespace {

struct GrabOptions {
  std::string camera, out;
  long long frames = 0;
  double timeoutS = kCameraOpenTimeoutS;
  double exposureS = 0;
  bool overwrite = false, list = false;
  std::vector<std::string> interfaces;  ///< --list: which of Aravis' interfaces (empty: gige, usb3)
};

nlohmann::json nullIfZero(std::int64_t v) { return v == 0 ? nlohmann::json() : nlohmann::json(v); }

void prepareOutDir(const std::string& out, bool overwrite) {
  std::error_code ec;
  const std::filesystem::path dir(out);
  if (std::filesystem::exists(dir, ec)) {
    if (!std::filesystem::is_directory(dir, ec)) throw UsageError("--out '" + out + "' exists and is not a folder");
    if (!std::filesystem::is_empty(dir, ec) && !overwrite)
      throw UsageError("--out '" + out + "' is not empty (give --overwrite to replace its frames)");
    for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
      const std::string name = e.path().filename().string();
      if ((name.rfind("frame_", 0) == 0 && e.path().extension() == ".png") || name == "frames.jsonl")
        std::filesystem::remove(e.path(), ec);
    }
  } else if (!std::filesystem::create_directories(dir, ec)) {
    throw std::runtime_error("cannot create --out folder '" + out + "': " + ec.message());
  }
}

std::string writeFrame(const std::filesystem::path& dir, std::uint64_t saved, const cv::Mat& image) {
  char name[32];
  std::snprintf(name, sizeof name, "frame_%06llu.png", static_cast<unsigned long long>(saved));
  const auto file = dir / name;
  bool ok = false;
  try {
    ok = cv::imwrite(file.string(), image);
  } catch (const cv::Exception& e) {
    throw std::runtime_error("cannot write '" + file.string() + "': " + e.what());
  }
  if (!ok) throw std::runtime_error("cannot write '" + file.string() + "'");
  return name;
}

int listCameras(const std::vector<std::string>& interfaces) {
#ifdef MTP_HAVE_ARAVIS
  GenicamSearch search{.gigeVision = false, .usb3Vision = false, .fake = false};
  const std::vector<std::string> asked = interfaces.empty() ? std::vector<std::string>{"gige", "usb3"} : interfaces;
  for (const std::string& i : asked) {
    if (i == "gige")
      search.gigeVision = true;
    else if (i == "usb3")
      search.usb3Vision = true;
    else if (i == "fake")
      search.fake = true;
    else
      throw UsageError("--interfaces: '" + i + "' is not one of gige, usb3, fake");
  }
  for (const auto& d : AravisCamera::list(search))
    printJsonLine({{"id", d.id},
                   {"vendor", d.vendor},
                   {"model", d.model},
                   {"serial", d.serial},
                   {"address", d.address},
                   {"protocol", d.protocol},
                   {"source", "aravis:" + (d.protocol == "GigEVision" && !d.address.empty() ? d.address : d.id)}});
  return 0;
#else
  (void)interfaces;
  throw UsageError("this build has no GenICam support (MTP_WITH_ARAVIS)");
#endif
}

int run(const GrabOptions& o) {
  if (o.list) return listCameras(o.interfaces);
  if (!o.interfaces.empty()) throw UsageError("--interfaces applies to --list");
  if (o.camera.empty() || o.out.empty() || o.frames <= 0)
    throw UsageError("--camera, --frames and --out are required (or --list)");
  auto kind = classifyCameraSource(o.camera);
  if (!kind.ok()) throw UsageError(kind.error().message);
  prepareOutDir(o.out, o.overwrite);
  const std::filesystem::path dir(o.out);
  std::ofstream lines(dir / "frames.jsonl", std::ios::trunc);
  if (!lines) throw std::runtime_error("cannot write '" + (dir / "frames.jsonl").string() + "'");
  SignalStop signals;
  std::uint64_t index = 0, saved = 0, dropped = 0, lostFrames = 0;
  auto emit = [&](nlohmann::json j) {
    j["index"] = index++;
    lines << j.dump() << '\n';
    lines.flush();
    if (!lines) throw std::runtime_error("cannot write '" + (dir / "frames.jsonl").string() + "'");
  };
  nlohmann::json summary = {{"ok", true}, {"camera", o.camera}, {"out", o.out}};
#ifdef MTP_HAVE_ARAVIS
  if (*kind == CameraSourceKind::Aravis) {
    auto g = parseGenicamSource(o.camera.substr(7));
    if (!g.ok()) throw UsageError(g.error().message);
    if (o.timeoutS > 0) g->settings.timeoutS = o.timeoutS;
    auto cam = AravisCamera::open(g->address, g->settings);
    if (!cam.ok()) throw std::runtime_error(cam.error().message);
    while (saved < static_cast<std::uint64_t>(o.frames) && signals.signal() == 0) {
      auto f = (*cam)->grab();
      if (!f.ok()) throw std::runtime_error(f.error().message + " (after " + std::to_string(saved) + " frames)");
      for (std::uint64_t k = f->lostBefore; k > 0; --k) {
        // GigE Vision 1.x ids run 1..65535 and wrap to 1.
        const std::uint64_t id =
            f->frameId <= 0xFFFF ? (f->frameId + 0xFFFF - 1 - k % 0xFFFF) % 0xFFFF + 1 : f->frameId - k;
        emit({{"frame_id", id}, {"status", "lost"}});
        ++lostFrames;
      }
      nlohmann::json j = {{"frame_id", f->frameId},
                          {"device_timestamp", f->deviceTimestampNs},
                          {"host_arrival_ns", f->hostArrivalNs},
                          {"status", f->status}};
      if (f->late) j["late"] = true;
      if (f->status == "ok") {
        j["mid_exposure_ns"] = f->midExposureNs;
        j["timestamp_error_ns"] = f->timestampErrorNs;
        j["file"] = writeFrame(dir, saved++, f->raw);
      } else {
        j["mid_exposure_ns"] = nullptr;
        ++dropped;
      }
      emit(j);
    }
    const AravisStreamStats s = (*cam)->statistics();
    summary["describe"] = (*cam)->describe();
    summary["pixel_format"] = (*cam)->pixelFormat();
    summary["completed"] = s.completed;
    summary["failed"] = s.failed;
    summary["lost"] = s.lost;
    summary["unbuffered"] = s.unbuffered;
    summary["missing_packets"] = s.missingPackets;
    summary["resent_packets"] = s.resentPackets;
    summary["underruns"] = s.underruns;
    summary["drift_ppm"] = (*cam)->clockMapping().driftEstimate() * 1e6;
    summary["transport_delay_us"] = static_cast<double>((*cam)->transportDelayNs()) / 1e3;
  }
#endif
  if (*kind != CameraSourceKind::Aravis) {
    auto cam = openCamera(o.camera, o.exposureS, o.timeoutS);
    if (!cam.ok()) throw std::runtime_error(cam.error().message);
    while (saved < static_cast<std::uint64_t>(o.frames) && signals.signal() == 0) {
      auto f = (*cam)->capture(0);
      if (!f.ok()) throw std::runtime_error(f.error().message + " (after " + std::to_string(saved) + " frames)");
      emit({{"frame_id", f->index},
            {"device_timestamp", nullptr},
            {"host_arrival_ns", nullptr},
            {"mid_exposure_ns", nullIfZero(f->exposureMidNs)},
            {"status", "ok"},
            {"file", writeFrame(dir, saved++, f->gray)}});
    }
    summary["describe"] = (*cam)->describe();
  }
  summary["frames"] = saved;
  summary["dropped"] = dropped;
  summary["lost_frames"] = lostFrames;
  if (signals.signal() != 0) summary["stopped_by"] = SignalStop::name(signals.signal());
  printJsonLine(summary);
  return 0;
}

Runner setup(CLI::App& sub) {
  auto o = std::make_shared<GrabOptions>();
  sub.add_option("--camera", o->camera,
                 "camera source (aravis:ADDRESS[?settings], gst:PIPELINE, index, URL, file, folder)");
  sub.add_option("--frames", o->frames, "complete frames to record")->check(integerAtLeast(1));
  sub.add_option("--out", o->out, "folder for frame_NNNNNN.png and frames.jsonl");
  sub.add_option("--timeout", o->timeoutS, "limit on opening and on each frame, s")->check(positiveNumber("s"));
  sub.add_option("--exposure", o->exposureS, "exposure time of a non-GenICam camera, s (mid-exposure stamp)")
      ->check(nonNegativeNumber("s"));
  sub.add_flag("--overwrite", o->overwrite, "replace the frames of a non-empty --out folder");
  sub.add_flag("--list", o->list, "list the GenICam cameras Aravis finds (GigE discovery broadcasts) and exit");
  sub.add_option("--interfaces", o->interfaces,
                 "with --list: the Aravis interfaces to ask, of gige (a broadcast), usb3, fake (Aravis' in-process "
                 "test camera: no network); default gige,usb3")
      ->delimiter(',');
  return [o] { return run(*o); };
}

const bool kRegistered =
    registerCommand({"grab", "Record frames from a camera (PNG as sent + frames.jsonl with timestamps)", &setup});

}  // namespace
}  // namespace mtp::cli
