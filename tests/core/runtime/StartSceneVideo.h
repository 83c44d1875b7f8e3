#pragma once
// Test helper: a video file (MJPEG .avi through cv::VideoWriter) of synthetic-camera frames of the
// runtime's start scene (the start target under the principal point, stage at rest, as LoopCore
// starts), so the hardware-camera path (VideoCaptureCamera) runs without a device.

#include <unistd.h>

#include <filesystem>
#include <opencv2/videoio.hpp>
#include <string>

#include "mtp/hw/SimulatedCamera.h"
#include "mtp/io/Setup.h"
#include "mtp/target/TargetRasterizer.h"

namespace mtp::testing_support {

/// Writes `frames` frames to a unique temp file; returns its path ("" when no writer is available).
inline std::filesystem::path writeStartSceneVideo(const Setup& setup, int frames, const std::string& tag) {
  static int calls = 0;
  const auto file =
      std::filesystem::temp_directory_path() /
      ("mtp-start-scene-" + tag + "-" + std::to_string(::getpid()) + "-" + std::to_string(++calls) + ".avi");
  TargetPlacement start;
  start.stripeIndex = 3 * (setup.lcd.columns / 2) + 1;
  start.rowIndex = setup.lcd.rows / 2;
  const Eigen::Vector2d ref = targetReferenceUm(setup.lcd, setup.target.pattern, start);
  SimulatedCamera cam(setup.camera, setup.lcd, setup.target, RenderSettings{}, 7);
  if (!cam.setScene(start, CameraPose{0, ref.x(), ref.y()}).ok()) return {};
  cv::VideoWriter w(file.string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 60,
                    cv::Size(setup.camera.width, setup.camera.height), false);
  if (!w.isOpened()) return {};
  for (int i = 0; i < frames; ++i) {
    auto f = cam.capture(i * 16'666'667LL);
    if (!f.ok()) return {};
    w.write(f->gray);
  }
  return file;
}

}  // namespace mtp::testing_support
