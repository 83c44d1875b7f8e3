// AravisCamera on Aravis' in-process Fake interface: frames from a FakeFrameSource, no sockets.
#include "mtp/hw/AravisCamera.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <random>
#include <thread>

#include "mtp/hw/FakeFrameSource.h"
#include "mtp/hw/HwErrc.h"
#include "mtp/hw/MonoDepth.h"

namespace mtp {
namespace {

constexpr const char* kFakeId = "Fake_1";

std::vector<cv::Mat> randomFrames(int n, int w, int h, int bits, std::uint64_t seed) {
  cv::RNG rng(seed);
  std::vector<cv::Mat> out;
  for (int i = 0; i < n; ++i) {
    cv::Mat m(h, w, bits == 8 ? CV_8UC1 : CV_16UC1);
    rng.fill(m, cv::RNG::UNIFORM, 0, 1 << bits);
    out.push_back(m);
  }
  return out;
}

bool equal(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && cv::countNonZero(a != b) == 0;
}

AravisCameraSettings fakeSettings(FakeFrameSource& src) {
  AravisCameraSettings s;
  s.fakeFrames = &src;
  s.frameRateHz = 200;
  s.exposureUs = 500;
  s.timeoutS = 2.0;
  return s;
}

class AravisFakeFormats : public ::testing::TestWithParam<std::string> {};

TEST_P(AravisFakeFormats, FramesAreBitExactAndScaledToTheEstimatorsEightBits) {
  const std::string format = GetParam();
  const int bits = *monoFormatBits(format);
  auto frames = randomFrames(3, 64, 48, bits, 7);
  auto src = FakeFrameSource::fromFrames(frames, format, {});
  ASSERT_TRUE(src.ok()) << src.error().message;
  auto cam = AravisCamera::open(kFakeId, fakeSettings(**src));
  ASSERT_TRUE(cam.ok()) << cam.error().message;
  EXPECT_EQ((*cam)->pixelFormat(), format);
  EXPECT_EQ((*cam)->width(), 64);
  EXPECT_EQ((*cam)->height(), 48);
  for (int k = 0; k < 6; ++k) {
    auto f = (*cam)->grab();
    ASSERT_TRUE(f.ok()) << f.error().message;
    ASSERT_EQ(f->status, "ok");
    EXPECT_EQ(f->bits, bits);
    EXPECT_TRUE(equal(f->raw, frames[k % 3])) << "frame " << k;
  }
  auto c = (*cam)->capture(0);
  ASSERT_TRUE(c.ok()) << c.error().message;
  ASSERT_EQ(c->gray.type(), CV_8UC1);
  // The 8 most significant used bits: a 12-bit 4095 is 255, 2048 is 128 (not 8 as v/257 gives).
  const cv::Mat& src6 = frames[6 % 3];
  cv::Mat expected;
  src6.convertTo(expected, CV_8U, 1.0 / (1 << (bits - 8)));
  EXPECT_TRUE(equal(c->gray, expected));
  EXPECT_EQ((*cam)->statistics().completed, 7u);
  EXPECT_EQ((*cam)->statistics().failed, 0u);
}

INSTANTIATE_TEST_SUITE_P(Mono, AravisFakeFormats, ::testing::Values("Mono8", "Mono10", "Mono12", "Mono16"));

TEST(AravisCamera, ARegionOfInterestIsCutFromTheSensor) {
  auto frames = randomFrames(2, 96, 80, 12, 3);
  auto src = FakeFrameSource::fromFrames(frames, "Mono12", {});
  ASSERT_TRUE(src.ok());
  auto s = fakeSettings(**src);
  s.roiX = 8, s.roiY = 4, s.roiWidth = 40, s.roiHeight = 36;
  auto cam = AravisCamera::open(kFakeId, s);
  ASSERT_TRUE(cam.ok()) << cam.error().message;
  EXPECT_EQ((*cam)->width(), 40);
  EXPECT_EQ((*cam)->height(), 36);
  for (int k = 0; k < 2; ++k) {
    auto f = (*cam)->grab();
    ASSERT_TRUE(f.ok()) << f.error().message;
    EXPECT_TRUE(equal(f->raw, frames[k](cv::Rect(8, 4, 40, 36)))) << k;
  }
}

TEST(AravisCamera, BuffersTooSmallForTheFrameAreDroppedAndCountedNeverHandedOn) {
  auto frames = randomFrames(1, 64, 64, 8, 5);
  auto src = FakeFrameSource::fromFrames(frames, "Mono8", {});
  ASSERT_TRUE(src.ok());
  auto s = fakeSettings(**src);
  s.roiX = 0, s.roiY = 0, s.roiWidth = 48, s.roiHeight = 48;
  s.timeoutS = 0.5;
  auto cam = AravisCamera::open(kFakeId, s);
  ASSERT_TRUE(cam.ok()) << cam.error().message;
  ASSERT_TRUE((*cam)->grab().ok());
  // Behind the driver's back the camera grows its frames beyond the stream's buffers: Aravis marks
  // them size_mismatch; then it shrinks them: complete buffers of the wrong size.
  ASSERT_TRUE((*cam)->setIntegerFeature("Height", 64).ok());
  int bad = 0;
  for (int k = 0; k < 20; ++k) {
    auto f = (*cam)->grab();
    ASSERT_TRUE(f.ok()) << f.error().message;
    if (f->status != "ok") {
      ++bad;
      EXPECT_EQ(f->status, "size_mismatch");
      EXPECT_TRUE(f->raw.empty());
    } else {
      EXPECT_EQ(f->raw.size(), cv::Size(48, 48));  // filled before the change
    }
  }
  EXPECT_GE(bad, 20 - s.buffers);  // all but those filled before the change
  ASSERT_TRUE((*cam)->setIntegerFeature("Height", 40).ok());
  for (int k = 0; k < 10; ++k) (void)(*cam)->grab();
  auto f = (*cam)->grab();
  ASSERT_TRUE(f.ok());
  EXPECT_EQ(f->status, "size_mismatch") << "a 48×40 frame from a 48×48 camera";
  auto s2 = (*cam)->statistics();
  EXPECT_EQ(s2.completed + s2.failed, 32u);
  EXPECT_GE(s2.failed, static_cast<std::uint64_t>(bad + 1));
  // capture() skips the damaged frames and gives up within its timeout, naming the camera.
  auto c = (*cam)->capture(0);
  ASSERT_FALSE(c.ok());
  EXPECT_NE(c.error().message.find("aravis:Fake_1"), std::string::npos) << c.error().message;
}

TEST(AravisCamera, MidExposureFollowsTheCamerasOwnDriftingClock) {
  const auto truth =
      std::filesystem::temp_directory_path() / ("mtp-aravis-truth-" + std::to_string(::getpid()) + ".jsonl");
  auto src =
      FakeFrameSource::fromFrames(randomFrames(1, 64, 48, 8, 1), "Mono8",
                                  {.driftPpm = 100, .lostRatio = 0, .seed = 1, .deviceStartNs = 777'000'000'000});
  ASSERT_TRUE(src.ok());
  ASSERT_TRUE((*src)->logTruthTo(truth).ok());
  auto cam = AravisCamera::open(kFakeId, fakeSettings(**src));
  ASSERT_TRUE(cam.ok()) << cam.error().message;
  std::vector<AravisFrame> got;
  for (int k = 0; k < 100; ++k) {
    auto f = (*cam)->grab();
    ASSERT_TRUE(f.ok()) << f.error().message;
    ASSERT_EQ(f->status, "ok");
    got.push_back(*f);
  }
  std::ifstream in(truth);
  std::map<std::int64_t, std::int64_t> trueMidByDevice;
  for (std::string line; std::getline(in, line);) {
    const auto j = nlohmann::json::parse(line);
    trueMidByDevice[j.at("device_timestamp").get<std::int64_t>()] = j.at("true_mid_exposure_ns").get<std::int64_t>();
  }
  double maxErr = 0;
  for (std::size_t k = 10; k < got.size(); ++k) {
    ASSERT_TRUE(trueMidByDevice.count(got[k].deviceTimestampNs)) << k;
    maxErr = std::max(maxErr,
                      std::abs(static_cast<double>(got[k].midExposureNs - trueMidByDevice[got[k].deviceTimestampNs])));
  }
  EXPECT_LE(maxErr, 0.2e6) << "ns";
  std::filesystem::remove(truth);
}

TEST(AravisCamera, BadInputIsRefusedNamingTheSource) {
  auto src = FakeFrameSource::fromFrames(randomFrames(1, 64, 48, 8, 1), "Mono8", {});
  ASSERT_TRUE(src.ok());
  {
    auto s = fakeSettings(**src);
    s.pixelFormat = "RGB8";
    auto cam = AravisCamera::open(kFakeId, s);
    ASSERT_FALSE(cam.ok());
    EXPECT_EQ(cam.error().code, HwErrc::CameraFormat);
    EXPECT_NE(cam.error().message.find("aravis:Fake_1"), std::string::npos) << cam.error().message;
    EXPECT_NE(cam.error().message.find("RGB8"), std::string::npos) << cam.error().message;
  }
  {
    auto s = fakeSettings(**src);
    s.maxPixels = 1000;
    auto cam = AravisCamera::open(kFakeId, s);
    ASSERT_FALSE(cam.ok());
    EXPECT_EQ(cam.error().code, HwErrc::CameraFormat);
    EXPECT_NE(cam.error().message.find("64×48"), std::string::npos) << cam.error().message;
  }
  {
    auto s = fakeSettings(**src);
    s.roiX = 0;  // only one of the four
    EXPECT_EQ(AravisCamera::open(kFakeId, s).error().code, HwErrc::CameraConfig);
  }
  auto none = AravisCamera::open("NoSuchCamera-42", {});
  ASSERT_FALSE(none.ok());
  EXPECT_EQ(none.error().code, HwErrc::CameraOpen);
  EXPECT_NE(none.error().message.find("aravis:NoSuchCamera-42"), std::string::npos) << none.error().message;
}

// A rendered source whose frames carry, in their first 8 pixels, the mid-exposure time they were
// drawn for and, in the next 4, the drawing's number.
struct StampingRenderer {
  std::int64_t drawn = 0;
  void operator()(std::int64_t midNs, cv::Mat& out) {
    ++drawn;
    out.setTo(7);
    for (int b = 0; b < 8; ++b) out.at<std::uint8_t>(0, b) = static_cast<std::uint8_t>(midNs >> (8 * b));
    for (int b = 0; b < 4; ++b) out.at<std::uint8_t>(0, 8 + b) = static_cast<std::uint8_t>(drawn >> (8 * b));
  }
};
std::int64_t stampedMid(const cv::Mat& m) {
  std::uint64_t v = 0;
  for (int b = 0; b < 8; ++b) v |= static_cast<std::uint64_t>(m.at<std::uint8_t>(0, b)) << (8 * b);
  return static_cast<std::int64_t>(v);
}
std::int64_t stampedNumber(const cv::Mat& m) {
  std::int64_t v = 0;
  for (int b = 0; b < 4; ++b) v |= static_cast<std::int64_t>(m.at<std::uint8_t>(0, 8 + b)) << (8 * b);
  return v;
}

TEST(AravisCamera, ARenderedSourceDrawsEachFrameAtTheMidExposureTheCameraStamps) {
  auto renderer = std::make_shared<StampingRenderer>();
  auto src =
      FakeFrameSource::rendered(64, 48, "Mono8", [renderer](std::int64_t t, cv::Mat& out) { (*renderer)(t, out); }, {});
  ASSERT_TRUE(src.ok()) << src.error().message;
  EXPECT_TRUE((*src)->isRendered());
  auto cam = AravisCamera::open(kFakeId, fakeSettings(**src));
  ASSERT_TRUE(cam.ok()) << cam.error().message;
  double maxErrNs = 0;
  std::int64_t previous = 0;
  for (int k = 0; k < 60; ++k) {
    auto f = (*cam)->grab();
    ASSERT_TRUE(f.ok()) << f.error().message;
    ASSERT_EQ(f->status, "ok");
    const std::int64_t drawnFor = stampedMid(f->raw);
    EXPECT_GT(drawnFor, previous) << "frame " << k;
    previous = drawnFor;
    EXPECT_EQ(f->raw.at<std::uint8_t>(47, 63), 7);
    // The clock mapping's mid-exposure is the time the scene was drawn for (after the envelope forms).
    if (k >= 10) maxErrNs = std::max(maxErrNs, std::abs(static_cast<double>(f->midExposureNs - drawnFor)));
  }
  EXPECT_LE(maxErrNs, 0.5e6) << "ns";
  // Bad sources are refused by name.
  EXPECT_EQ(FakeFrameSource::rendered(0, 48, "Mono8", [](std::int64_t, cv::Mat&) {}, {}).error().code,
            HwErrc::CameraFormat);
  EXPECT_EQ(FakeFrameSource::rendered(64, 48, "Mono8", nullptr, {}).error().code, HwErrc::CameraFormat);
  EXPECT_EQ(FakeFrameSource::rendered(64, 48, "RGB8", [](std::int64_t, cv::Mat&) {}, {}).error().code,
            HwErrc::CameraFormat);
}

TEST(AravisCamera, WithNewestFrameCaptureTakesTheLatestArrivalAndCountsThoseItPassedOver) {
  auto renderer = std::make_shared<StampingRenderer>();
  auto src =
      FakeFrameSource::rendered(64, 48, "Mono8", [renderer](std::int64_t t, cv::Mat& out) { (*renderer)(t, out); }, {});
  ASSERT_TRUE(src.ok()) << src.error().message;
  auto s = fakeSettings(**src);
  s.newestFrame = true;
  s.buffers = 64;  // room for every frame that arrives while nobody captures
  auto cam = AravisCamera::open(kFakeId, s);
  ASSERT_TRUE(cam.ok()) << cam.error().message;
  ASSERT_TRUE((*cam)->grab().ok());
  std::this_thread::sleep_for(std::chrono::milliseconds(60));  // ≈ 12 frames at 200 Hz queue up
  auto c = (*cam)->capture(0);
  ASSERT_TRUE(c.ok()) << c.error().message;
  const auto st = (*cam)->statistics();
  EXPECT_GE(st.skipped, 1u);
  // Nothing older was left behind: the next frame in the queue is the one drawn after it.
  auto next = (*cam)->grab();
  ASSERT_TRUE(next.ok()) << next.error().message;
  ASSERT_EQ(next->status, "ok");
  EXPECT_EQ(stampedNumber(next->raw), stampedNumber(c->gray) + 1);
}

TEST(AravisCamera, FramesInAnotherPixelFormatAreDroppedAndCaptureNamesTheSourceWithinItsTimeout) {
  auto src = FakeFrameSource::fromFrames(randomFrames(1, 64, 48, 8, 1), "Mono8", {});
  ASSERT_TRUE(src.ok());
  auto s = fakeSettings(**src);
  s.timeoutS = 0.5;
  auto cam = AravisCamera::open(kFakeId, s);
  ASSERT_TRUE(cam.ok()) << cam.error().message;
  ASSERT_TRUE((*cam)->grab().ok());
  // Behind the driver's back the camera switches to BayerRG8 (PFNC 0x01080009): frames of the
  // same size in a format the estimators cannot read.
  ASSERT_TRUE((*cam)->setIntegerFeature("PixelFormat", 0x01080009).ok());
  int changed = 0;
  for (int k = 0; k < 20; ++k) {
    auto f = (*cam)->grab();
    ASSERT_TRUE(f.ok()) << f.error().message;
    if (f->status == "ok") continue;  // filled before the change
    ++changed;
    EXPECT_EQ(f->status, "format_changed");
    EXPECT_TRUE(f->raw.empty());
  }
  EXPECT_GE(changed, 20 - s.buffers);
  const auto t0 = std::chrono::steady_clock::now();
  auto c = (*cam)->capture(0);
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_FALSE(c.ok());
  EXPECT_EQ(c.error().code, HwErrc::CameraTimeout);
  EXPECT_NE(c.error().message.find("aravis:Fake_1"), std::string::npos) << c.error().message;
  EXPECT_NE(c.error().message.find("format_changed"), std::string::npos) << c.error().message;
  EXPECT_LT(took, 5.0);  // a hang bound, not a speed figure: the timeout is 0.5 s
}

TEST(FakeFrameSource, RefusesFramesThatDoNotFitTheFormat) {
  EXPECT_FALSE(FakeFrameSource::fromFrames({}, "Mono8", {}).ok());
  EXPECT_FALSE(FakeFrameSource::fromFrames(randomFrames(1, 40, 40, 8, 1), "Mono12", {}).ok());
  auto tooBig = randomFrames(1, 40, 40, 16, 1);
  EXPECT_EQ(FakeFrameSource::fromFrames(tooBig, "Mono12", {}).error().code, HwErrc::CameraFormat);
  EXPECT_FALSE(FakeFrameSource::fromFrames(randomFrames(1, 40, 40, 8, 1), "BayerRG8", {}).ok());
  EXPECT_FALSE(FakeFrameSource::fromFolder("/no/such/folder", "", {}).ok());
}

}  // namespace
}  // namespace mtp
