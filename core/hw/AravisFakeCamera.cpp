#include "mtp/hw/AravisFakeCamera.h"

#include <arv.h>

#include "AravisFakeFill.h"
#include "mtp/hw/FakeFrameSource.h"
#include "mtp/hw/HwErrc.h"

namespace mtp {

struct AravisFakeCamera::Impl {
  std::string address;
  ArvGvFakeCamera* gv = nullptr;
  aravis_detail::FillContext fill;
  ~Impl() {
    if (gv == nullptr) return;
    // Back to Aravis' own pattern first: set_fill_pattern takes the fill lock, so once it returns
    // no fill of ours runs (nor touches `gv`) while the camera thread is joined in the unref.
    arv_fake_camera_set_fill_pattern(arv_gv_fake_camera_get_fake_camera(gv), nullptr, nullptr);
    g_object_unref(gv);
  }
};

AravisFakeCamera::AravisFakeCamera(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
AravisFakeCamera::~AravisFakeCamera() = default;

Result<std::unique_ptr<AravisFakeCamera>> AravisFakeCamera::start(const std::string& listenAddress,
                                                                  FakeFrameSource& source, const Options& options) {
  if (listenAddress.empty()) return Error{HwErrc::CameraOpen, "fake camera: no listen address given"};
  if (!(options.frameRateHz > 0 && options.frameRateHz <= 1000))
    return Error{HwErrc::CameraOpen, "fake camera: frame rate must be in (0, 1000] Hz"};
  if (!(options.exposureUs >= 10 && options.exposureUs <= 1e7))
    return Error{HwErrc::CameraOpen, "fake camera: exposure must be in [10, 10^7] µs"};
  auto xml = aravis_detail::fakeGenicamFile();
  if (!xml.ok()) return xml.error();
  auto impl = std::make_unique<Impl>();
  impl->address = listenAddress;
  impl->gv = arv_gv_fake_camera_new_full(listenAddress.c_str(), options.serial.c_str(), xml->c_str());
  if (impl->gv == nullptr || !arv_gv_fake_camera_is_running(impl->gv))
    return Error{HwErrc::CameraOpen, "fake camera cannot listen on '" + listenAddress +
                                         "' (no local interface with that address or name, or UDP port 3956 is taken)"};
  impl->fill.source = &source;
  impl->fill.gvCamera = G_OBJECT(impl->gv);
  aravis_detail::serveFromSource(arv_gv_fake_camera_get_fake_camera(impl->gv), &impl->fill, options.frameRateHz,
                                 options.exposureUs);
  return std::unique_ptr<AravisFakeCamera>(new AravisFakeCamera(std::move(impl)));
}

const std::string& AravisFakeCamera::listenAddress() const { return impl_->address; }
std::uint64_t AravisFakeCamera::framesServed() const { return impl_->fill.served.load(std::memory_order_acquire); }

}  // namespace mtp
