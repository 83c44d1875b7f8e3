#include "mtp/hw/GenicamControl.h"

#include "mtp/hw/GenicamSource.h"
#include "mtp/hw/HwErrc.h"

namespace mtp {
namespace {

[[maybe_unused]] Error notBuiltIn(const std::string& what) {
  return Error{HwErrc::CameraSource, what +
                                         ": this build has no GenICam support (configure with MTP_WITH_ARAVIS=ON, "
                                         "libaravis-dev installed)"};
}

}  // namespace

bool genicamAvailable() {
#ifdef MTP_HAVE_ARAVIS
  return true;
#else
  return false;
#endif
}

Result<std::vector<AravisDeviceInfo>> listGenicamCameras(const GenicamSearch& search) {
#ifdef MTP_HAVE_ARAVIS
  return AravisCamera::list(search);
#else
  (void)search;
  return notBuiltIn("cannot list GenICam cameras");
#endif
}

std::string genicamSourceFor(const AravisDeviceInfo& camera) {
  GenicamSource g;
  const bool gige = camera.protocol == "GigEVision" && !camera.address.empty();
  g.address = gige ? camera.address : camera.id;
  g.settings.fakeInterface = camera.protocol == "Fake";
  return "aravis:" + formatGenicamSource(g);
}

Result<GenicamFeatures> genicamFeatures(const std::string& source) {
  if (source.rfind("aravis:", 0) != 0)
    return Error{HwErrc::CameraSource, "camera '" + source + "' is not a GenICam camera (aravis:ADDRESS[?settings])"};
  auto g = parseGenicamSource(source.substr(7));
  if (!g.ok()) return g.error();
#ifdef MTP_HAVE_ARAVIS
  auto cam = AravisCamera::openControl(g->address, g->settings);
  if (!cam.ok()) return cam.error();
  return (*cam)->features();
#else
  return notBuiltIn("camera '" + source + "'");
#endif
}

}  // namespace mtp
