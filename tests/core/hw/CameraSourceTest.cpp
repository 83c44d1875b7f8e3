#include "mtp/hw/CameraSource.h"
#include "mtp/hw/GenicamSource.h"
#include "mtp/hw/HwErrc.h"

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <thread>

namespace mtp {
namespace {

std::filesystem::path uniqueTemp(const std::string& name) {
  static int calls = 0;
  return std::filesystem::temp_directory_path() /
         ("mtp-camsrc-" + std::to_string(::getpid()) + "-" + std::to_string(++calls) + "-" + name);
}

TEST(CameraSource, ClassifiesIndexUrlFolderAndFile) {
  EXPECT_EQ(*classifyCameraSource("0"), CameraSourceKind::DeviceIndex);
  EXPECT_EQ(*classifyCameraSource("12"), CameraSourceKind::DeviceIndex);
  EXPECT_EQ(*classifyCameraSource("rtsp://10.0.0.2/stream"), CameraSourceKind::Url);
  const auto dir = uniqueTemp("dir");
  std::filesystem::create_directories(dir);
  EXPECT_EQ(*classifyCameraSource(dir.string()), CameraSourceKind::Folder);
  const auto file = dir / "clip.avi";
  std::ofstream(file) << "x";
  EXPECT_EQ(*classifyCameraSource(file.string()), CameraSourceKind::File);
  EXPECT_EQ(*classifyCameraSource("/dev/null"), CameraSourceKind::File);  // device nodes open by name
  std::filesystem::remove_all(dir);
}

TEST(CameraSource, AStreamThatNeverAnswersTimesOutNamingIt) {
  // Listening, never accepting: the connection is made, no byte ever comes back (a hung server;
  // without the timeout OpenCV's FFmpeg back-end waits ≈ 30 s).
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  ASSERT_GE(fd, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t len = sizeof a;
  ASSERT_EQ(::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
  ASSERT_EQ(::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len), 0);
  ASSERT_EQ(::listen(fd, 8), 0);
  const std::string url = "http://127.0.0.1:" + std::to_string(ntohs(a.sin_port)) + "/stream";
  auto c = openCamera(url, 0.0, 0.3);
  ::close(fd);
  ASSERT_FALSE(c.ok());
  EXPECT_EQ(c.error().code, HwErrc::CameraTimeout) << c.error().message;
  EXPECT_NE(c.error().message.find(url), std::string::npos);
  EXPECT_NE(c.error().message.find("0.3 s"), std::string::npos) << c.error().message;
}

TEST(CameraSource, BadSourcesAreRefusedWithAMessageNamingThem) {
  for (const std::string bad : {"", "   ", "123456", "/no/such/clip.avi", "line\nbreak"}) {
    auto k = classifyCameraSource(bad);
    ASSERT_FALSE(k.ok()) << bad;
    EXPECT_EQ(k.error().code, HwErrc::CameraSource);
    auto c = openCamera(bad);
    ASSERT_FALSE(c.ok());
    EXPECT_FALSE(c.error().message.empty());
  }
  EXPECT_NE(classifyCameraSource("/no/such/clip.avi").error().message.find("/no/such/clip.avi"), std::string::npos);
  // A file that exists but is no video: the open fails naming it (no crash).
  const auto junk = uniqueTemp("junk.avi");
  std::ofstream(junk) << "not a video";
  auto c = openCamera(junk.string());
  ASSERT_FALSE(c.ok());
  EXPECT_EQ(c.error().code, HwErrc::CameraOpen);
  EXPECT_NE(c.error().message.find(junk.string()), std::string::npos);
  std::filesystem::remove(junk);
  // A device index with no device behind it (9999 never exists here).
  auto d = openCamera("9999");
  ASSERT_FALSE(d.ok());
  EXPECT_EQ(d.error().code, HwErrc::CameraOpen);
}

TEST(CameraSource, OpensAVideoFileAndAFrameFolder) {
  const auto dir = uniqueTemp("media");
  std::filesystem::create_directories(dir / "frames");
  const auto video = dir / "clip.avi";
  cv::VideoWriter w(video.string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 30, cv::Size(64, 48), false);
  ASSERT_TRUE(w.isOpened());
  for (int i = 0; i < 3; ++i) w.write(cv::Mat(48, 64, CV_8UC1, cv::Scalar(40 + 80 * i)));
  w.release();
  cv::imwrite((dir / "frames" / "a.png").string(), cv::Mat(8, 8, CV_8UC1, cv::Scalar(7)));

  auto v = openCamera(video.string());
  ASSERT_TRUE(v.ok()) << v.error().message;
  for (int i = 0; i < 3; ++i) {
    auto f = (*v)->capture(0);
    ASSERT_TRUE(f.ok()) << i << f.error().message;
    EXPECT_EQ(f->gray.type(), CV_8UC1);
    EXPECT_NEAR(f->gray.at<uchar>(24, 32), 40 + 80 * i, 4);  // MJPEG is lossy, flat frames nearly exact
  }
  EXPECT_EQ((*v)->capture(0).error().code, HwErrc::CameraEnd);
  auto r = openCamera((dir / "frames").string());
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ((*r)->capture(5)->gray.at<uchar>(0, 0), 7);
  std::filesystem::remove_all(dir);
}

TEST(CameraSource, ClassifiesAravisAndGstreamerSourcesAndRefusesBadOnes) {
  EXPECT_EQ(*classifyCameraSource("aravis:192.168.10.20"), CameraSourceKind::Aravis);
  EXPECT_EQ(*classifyCameraSource("aravis:GV01?pixel_format=Mono12&roi=0,0,640,480&fps=60"), CameraSourceKind::Aravis);
  EXPECT_EQ(*classifyCameraSource("gst:videotestsrc ! appsink"), CameraSourceKind::Gstreamer);
  for (const std::string bad : {"aravis:", "aravis:cam?fps=-1", "aravis:cam?pixel_format=RGB8", "aravis:cam?roi=1,2,3",
                                "aravis:cam?colour=red", "aravis:cam?trigger=sometimes", "gst:", "gst:   "}) {
    auto k = classifyCameraSource(bad);
    ASSERT_FALSE(k.ok()) << bad;
    EXPECT_EQ(k.error().code, HwErrc::CameraSource) << bad;
  }
  EXPECT_NE(classifyCameraSource("aravis:cam?colour=red").error().message.find("colour"), std::string::npos);
}

TEST(CameraSource, GenicamSettingsAreParsed) {
  auto g = parseGenicamSource(
      "10.0.0.5?pixel_format=Mono10&roi=8,4,640,480&exposure_us=1500&gain=3&fps=120&trigger=Line1&packet_size=8192&"
      "socket_buffer=1048576&resend=0&timestamp=end&readout_us=250&timeout_s=0.5&buffers=16");
  ASSERT_TRUE(g.ok()) << g.error().message;
  EXPECT_EQ(g->address, "10.0.0.5");
  const AravisCameraSettings& s = g->settings;
  EXPECT_EQ(s.pixelFormat, "Mono10");
  EXPECT_EQ(*s.roiX, 8);
  EXPECT_EQ(*s.roiHeight, 480);
  EXPECT_EQ(*s.exposureUs, 1500);
  EXPECT_EQ(*s.gain, 3);
  EXPECT_EQ(*s.frameRateHz, 120);
  EXPECT_EQ(s.trigger, TriggerMode::Hardware);
  EXPECT_EQ(s.triggerLine, "Line1");
  EXPECT_EQ(*s.packetSizeBytes, 8192);
  EXPECT_EQ(*s.socketBufferBytes, 1048576);
  EXPECT_FALSE(s.packetResend);
  EXPECT_EQ(s.timestampMarks, TimestampMark::ExposureEnd);
  EXPECT_EQ(s.readoutDelayNs, 250000);
  EXPECT_EQ(s.timeoutS, 0.5);
  EXPECT_EQ(s.buffers, 16);
}

TEST(CameraSource, AGstreamerPipelineOpensOrFailsNamingItWithinTheTimeout) {
  auto ok = openCamera("gst:videotestsrc ! video/x-raw,width=64,height=48 ! videoconvert ! appsink", 0.0, 5.0);
  ASSERT_TRUE(ok.ok()) << ok.error().message;
  auto f = (*ok)->capture(0);
  ASSERT_TRUE(f.ok()) << f.error().message;
  EXPECT_EQ(f->gray.size(), cv::Size(64, 48));
  EXPECT_EQ(f->gray.type(), CV_8UC1);
  auto bad = openCamera("gst:nosuchelement ! appsink", 0.0, 5.0);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().code, HwErrc::CameraOpen);
  EXPECT_NE(bad.error().message.find("gst:nosuchelement ! appsink"), std::string::npos) << bad.error().message;
  // A pipeline that does not preroll (identity holds its first buffer 3 s): bounded by the timeout.
  auto slow = openCamera("gst:videotestsrc ! identity sleep-time=3000000 ! videoconvert ! appsink", 0.0, 0.5);
  ASSERT_FALSE(slow.ok());
  EXPECT_EQ(slow.error().code, HwErrc::CameraTimeout) << slow.error().message;
  EXPECT_NE(slow.error().message.find("identity"), std::string::npos) << slow.error().message;
}

TEST(CameraSource, NewestIsKeptOnlyWhenGivenAndRoundTrips) {
  auto unset = parseGenicamSource("cam");
  ASSERT_TRUE(unset.ok());
  EXPECT_FALSE(unset->newest.has_value()) << "unset: the opener decides";
  for (const bool v : {false, true}) {
    auto g = parseGenicamSource(std::string("cam?newest=") + (v ? "1" : "0"));
    ASSERT_TRUE(g.ok()) << g.error().message;
    ASSERT_TRUE(g->newest.has_value());
    EXPECT_EQ(*g->newest, v);
    EXPECT_EQ(g->settings.newestFrame, v);
    EXPECT_EQ(formatGenicamSource(*g), std::string("cam?newest=") + (v ? "1" : "0"));
  }
  auto bad = parseGenicamSource("cam?newest=yes");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("newest"), std::string::npos) << bad.error().message;
}

#ifdef MTP_HAVE_ARAVIS
TEST(CameraSource, ARunsGenicamCameraTakesTheNewestFrameUnlessTheSourceSaysOtherwise) {
  // openCamera opens the loop's and the previews' camera: the latest exposure (Fig 5.6), not the
  // oldest queued one; `newest=0` asks for every frame in order. Aravis' own Fake camera at 200 Hz:
  // 300 ms between two captures queue many frames.
  for (const auto& [source, newest] : {std::pair<std::string, bool>{"aravis:Fake_1?fake=1&fps=200", true},
                                       {"aravis:Fake_1?fake=1&fps=200&newest=0", false}}) {
    auto c = openCamera(source, 0.0, 2.0);
    ASSERT_TRUE(c.ok()) << source << ": " << c.error().message;
    auto* a = dynamic_cast<AravisCamera*>(c->get());
    ASSERT_NE(a, nullptr) << source;
    ASSERT_TRUE((*c)->capture(0).ok()) << source;
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    auto f = (*c)->capture(1);
    ASSERT_TRUE(f.ok()) << source << ": " << f.error().message;
    EXPECT_EQ(a->statistics().skipped > 0, newest) << source << ": skipped " << a->statistics().skipped;
  }
}

TEST(CameraSource, AnUnknownGenicamCameraIsNamed) {
  auto c = openCamera("aravis:NoSuchCamera-7", 0.0, 1.0);
  ASSERT_FALSE(c.ok());
  EXPECT_EQ(c.error().code, HwErrc::CameraOpen);
  EXPECT_NE(c.error().message.find("aravis:NoSuchCamera-7"), std::string::npos) << c.error().message;
}
#endif

}  // namespace
}  // namespace mtp
