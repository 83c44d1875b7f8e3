#pragma once
// Test helper: a video file (MJPEG .avi through cv::VideoWriter) of synthetic-camera frames of the
// runtime's start scene (the start target under the principal point, stage at rest, as LoopCore
// starts), so the hardware-camera path (VideoCaptureCamera) runs without a device.

#include <unistd.h>

#include <filesystem>
#include <opencv2/videoio.hpp>
#include <string>

#include "mtp/io/Setup.h"
#include "mtp/sim/SimulatedBench.h"

namespace mtp::testing_support {

/// Writes `frames` frames to a unique temp file; returns its path ("" when no writer is available).
inline std::filesystem::path writeStartSceneVideo(const Setup& setup, int frames, const std::string& tag) {
  static int calls = 0;
  const auto file =
      std::filesystem::temp_directory_path() /
      ("mtp-start-scene-" + tag + "-" + std::to_string(::getpid()) + "-" + std::to_string(++calls) + ".avi");
  SimulatedBench sim(setup, SimulationTruth::forRuns(7, 0.001));
  TargetState start;
  start.placement = sim.centrePlacement();
  (void)sim.lcd().show(start);
  Camera& cam = sim.camera();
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
