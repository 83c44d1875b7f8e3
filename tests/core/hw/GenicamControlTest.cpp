// GenicamControl on Aravis' in-process Fake interface (no sockets: GigE and USB3 Vision are not
// asked), and GenicamSource's formatting read back by its parser.
#include "mtp/hw/GenicamControl.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "mtp/hw/GenicamSource.h"
#include "mtp/hw/HwErrc.h"

namespace mtp {
namespace {

constexpr GenicamSearch kFakeOnly{.gigeVision = false, .usb3Vision = false, .fake = true};

bool has(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

TEST(GenicamSource, FormattedSettingsReadBackAsThemselves) {
  GenicamSource g;
  g.address = "Fake_1";
  AravisCameraSettings& s = g.settings;
  s.pixelFormat = "Mono12";
  s.roiX = 8, s.roiY = 4, s.roiWidth = 320, s.roiHeight = 240;
  s.exposureUs = 1234.5;
  s.gain = 0.1;
  s.frameRateHz = 59.94;
  s.trigger = TriggerMode::Hardware;
  s.triggerLine = "Line2";
  s.packetSizeBytes = 8192;
  s.timestampMarks = TimestampMark::ExposureEnd;
  s.readoutDelayNs = 12'500;
  s.timeoutS = 0.75;
  s.buffers = 4;
  s.fakeInterface = true;
  const std::string text = formatGenicamSource(g);
  EXPECT_EQ(
      text.rfind("Fake_1?pixel_format=Mono12&roi=8,4,320,240&exposure_us=1234.5&gain=0.1&fps=59.94&trigger=Line2", 0),
      0u)
      << text;
  auto back = parseGenicamSource(text);
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(formatGenicamSource(*back), text);
  EXPECT_EQ(back->settings.exposureUs, s.exposureUs);
  EXPECT_EQ(back->settings.gain, s.gain);
  EXPECT_EQ(back->settings.frameRateHz, s.frameRateHz);
  EXPECT_EQ(back->settings.triggerLine, "Line2");
  EXPECT_EQ(back->settings.readoutDelayNs, 12'500);
  EXPECT_TRUE(back->settings.fakeInterface);
  // Defaults are left out.
  EXPECT_EQ(formatGenicamSource(GenicamSource{"192.168.1.20", {}, {}}), "192.168.1.20");
  auto fake = parseGenicamSource("Fake_1?fake=2");
  ASSERT_FALSE(fake.ok());
  EXPECT_NE(fake.error().message.find("fake"), std::string::npos);
}

#ifdef MTP_HAVE_ARAVIS

TEST(GenicamControl, ListsTheFakeCameraOnlyWhenAskedAndNamesItsSource) {
  ASSERT_TRUE(genicamAvailable());
  auto none = listGenicamCameras({.gigeVision = false, .usb3Vision = false, .fake = false});
  ASSERT_TRUE(none.ok());
  EXPECT_TRUE(none->empty());
  auto found = listGenicamCameras(kFakeOnly);
  ASSERT_TRUE(found.ok()) << found.error().message;
  ASSERT_EQ(found->size(), 1u);
  const AravisDeviceInfo& c = found->front();
  EXPECT_EQ(c.protocol, "Fake");
  EXPECT_EQ(c.vendor, "Aravis");
  EXPECT_EQ(genicamSourceFor(c), "aravis:" + c.id + "?fake=1");
  // A GigE camera is named by its address (opened without discovery).
  EXPECT_EQ(genicamSourceFor({"Basler-123", "Basler", "acA", "123", "192.168.7.20", "GigEVision"}),
            "aravis:192.168.7.20");
  EXPECT_EQ(genicamSourceFor({"Basler-acA-456", "Basler", "acA", "456", "", "USB3Vision"}), "aravis:Basler-acA-456");
}

TEST(GenicamControl, ReadsTheFeaturesWithTheCamerasLimits) {
  auto f = genicamFeatures("aravis:Fake_1?fake=1");
  ASSERT_TRUE(f.ok()) << f.error().message;
  EXPECT_EQ(f->vendor, "Aravis");
  EXPECT_EQ(f->model, "Fake");
  // Aravis' fake camera: ExposureTimeAbs in [10, 10⁷] µs, GainRaw 0..10, the rate of a period of
  // 1000..10⁷ µs, a 2048 × 2048 sensor, Mono8 among its formats, trigger sources Line0 and Software.
  ASSERT_TRUE(f->exposureUs.available);
  EXPECT_EQ(f->exposureUs.feature, "ExposureTimeAbs");
  EXPECT_EQ(f->exposureUs.unit, "µs");
  EXPECT_DOUBLE_EQ(f->exposureUs.min, 10.0);
  EXPECT_DOUBLE_EQ(f->exposureUs.max, 1e7);
  EXPECT_DOUBLE_EQ(f->exposureUs.increment, 0.0);  // a Float without <Inc>: any value
  EXPECT_GE(f->exposureUs.value, f->exposureUs.min);
  EXPECT_LE(f->exposureUs.value, f->exposureUs.max);
  ASSERT_TRUE(f->gain.available);
  EXPECT_EQ(f->gain.feature, "GainRaw");
  EXPECT_EQ(f->gain.unit, "");
  EXPECT_DOUBLE_EQ(f->gain.min, 0.0);
  EXPECT_DOUBLE_EQ(f->gain.max, 10.0);
  EXPECT_DOUBLE_EQ(f->gain.increment, 1.0);
  ASSERT_TRUE(f->frameRateHz.available);
  EXPECT_EQ(f->frameRateHz.unit, "Hz");
  EXPECT_GT(f->frameRateHz.value, 0.0);
  ASSERT_TRUE(f->roiWidth.available && f->roiHeight.available && f->roiX.available && f->roiY.available);
  EXPECT_EQ(f->roiWidth.unit, "px");
  EXPECT_DOUBLE_EQ(f->roiWidth.min, 1.0);
  EXPECT_GE(f->roiWidth.max, f->roiWidth.value);
  EXPECT_DOUBLE_EQ(f->roiWidth.increment, 1.0);
  ASSERT_TRUE(f->pixelFormat.available);
  EXPECT_TRUE(has(f->pixelFormat.entries, "Mono8"));
  EXPECT_TRUE(has(f->pixelFormat.entries, f->pixelFormat.value));
  ASSERT_TRUE(f->trigger.available);
  EXPECT_EQ(f->trigger.value, "free");
  EXPECT_EQ(f->trigger.entries, (std::vector<std::string>{"free", "Line0", "software"}));
}

TEST(GenicamControl, AppliesTheSourcesSettingsAndReadsBackWhatTheCameraRunsWith) {
  auto f = genicamFeatures("aravis:Fake_1?pixel_format=Mono16&roi=16,8,320,240&exposure_us=2500&gain=3&fps=25&fake=1");
  ASSERT_TRUE(f.ok()) << f.error().message;
  EXPECT_EQ(f->pixelFormat.value, "Mono16");
  EXPECT_DOUBLE_EQ(f->roiX.value, 16);
  EXPECT_DOUBLE_EQ(f->roiY.value, 8);
  EXPECT_DOUBLE_EQ(f->roiWidth.value, 320);
  EXPECT_DOUBLE_EQ(f->roiHeight.value, 240);
  EXPECT_DOUBLE_EQ(f->exposureUs.value, 2500);
  EXPECT_DOUBLE_EQ(f->gain.value, 3);
  EXPECT_NEAR(f->frameRateHz.value, 25, 1e-9);
  auto sw = genicamFeatures("aravis:Fake_1?trigger=software&fake=1");
  ASSERT_TRUE(sw.ok()) << sw.error().message;
  EXPECT_EQ(sw->trigger.value, "software");
  auto line = genicamFeatures("aravis:Fake_1?trigger=Line0&fake=1");
  ASSERT_TRUE(line.ok()) << line.error().message;
  EXPECT_EQ(line->trigger.value, "Line0");
}

TEST(GenicamControl, BadInputIsRefusedNamingTheSourceOrTheSetting) {
  auto notGenicam = genicamFeatures("/dev/video0");
  ASSERT_FALSE(notGenicam.ok());
  EXPECT_EQ(notGenicam.error().code, HwErrc::CameraSource);
  EXPECT_NE(notGenicam.error().message.find("/dev/video0"), std::string::npos);
  auto badKey = genicamFeatures("aravis:Fake_1?exposure_us=-3&fake=1");
  ASSERT_FALSE(badKey.ok());
  EXPECT_EQ(badKey.error().code, HwErrc::CameraSource);
  EXPECT_NE(badKey.error().message.find("exposure_us"), std::string::npos);
  // Without fake=1 the Fake interface is not asked: no such camera.
  auto unknown = genicamFeatures("aravis:Fake_1");
  ASSERT_FALSE(unknown.ok());
  EXPECT_EQ(unknown.error().code, HwErrc::CameraOpen);
  EXPECT_NE(unknown.error().message.find("aravis:Fake_1"), std::string::npos);
  // Below the camera's limit (10 µs): Aravis refuses, the error names the source and the value.
  auto low = genicamFeatures("aravis:Fake_1?exposure_us=5&fake=1");
  ASSERT_FALSE(low.ok());
  EXPECT_EQ(low.error().code, HwErrc::CameraConfig);
  EXPECT_NE(low.error().message.find("exposure"), std::string::npos) << low.error().message;
  auto wide = genicamFeatures("aravis:Fake_1?roi=0,0,4096,64&fake=1");
  ASSERT_FALSE(wide.ok());
  EXPECT_EQ(wide.error().code, HwErrc::CameraConfig) << wide.error().message;
}

TEST(GenicamControl, AControlOnlyCameraRefusesToGrab) {
  AravisCameraSettings settings;
  settings.fakeInterface = true;
  auto cam = AravisCamera::openControl("Fake_1", settings);
  ASSERT_TRUE(cam.ok()) << cam.error().message;
  auto g = (*cam)->grab();
  ASSERT_FALSE(g.ok());
  EXPECT_EQ(g.error().code, HwErrc::CameraConfig);
  EXPECT_EQ((*cam)->statistics().completed, 0u);
}

#else

TEST(GenicamControl, WithoutAravisEveryCallSaysSo) {
  EXPECT_FALSE(genicamAvailable());
  auto l = listGenicamCameras(kFakeOnly);
  ASSERT_FALSE(l.ok());
  EXPECT_EQ(l.error().code, HwErrc::CameraSource);
  EXPECT_NE(l.error().message.find("MTP_WITH_ARAVIS"), std::string::npos);
  auto f = genicamFeatures("aravis:Fake_1?fake=1");
  ASSERT_FALSE(f.ok());
  EXPECT_NE(f.error().message.find("aravis:Fake_1"), std::string::npos);
}

#endif

}  // namespace
}  // namespace mtp
