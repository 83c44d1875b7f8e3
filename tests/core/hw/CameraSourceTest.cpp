#include "mtp/hw/CameraSource.h"

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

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
  EXPECT_EQ(c.error().code, "camera_timeout") << c.error().message;
  EXPECT_NE(c.error().message.find(url), std::string::npos);
  EXPECT_NE(c.error().message.find("0.3 s"), std::string::npos) << c.error().message;
}

TEST(CameraSource, BadSourcesAreRefusedWithAMessageNamingThem) {
  for (const std::string bad : {"", "   ", "123456", "/no/such/clip.avi", "line\nbreak"}) {
    auto k = classifyCameraSource(bad);
    ASSERT_FALSE(k.ok()) << bad;
    EXPECT_EQ(k.error().code, "camera_source");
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
  EXPECT_EQ(c.error().code, "camera_open");
  EXPECT_NE(c.error().message.find(junk.string()), std::string::npos);
  std::filesystem::remove(junk);
  // A device index with no device behind it (9999 never exists here).
  auto d = openCamera("9999");
  ASSERT_FALSE(d.ok());
  EXPECT_EQ(d.error().code, "camera_open");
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
  EXPECT_EQ((*v)->capture(0).error().code, "camera_end");
  auto r = openCamera((dir / "frames").string());
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ((*r)->capture(5)->gray.at<uchar>(0, 0), 7);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace mtp
