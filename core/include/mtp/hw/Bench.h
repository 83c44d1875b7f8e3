#pragma once
// The hardware seam: everything a run or a calibration touches — the stage drive, the camera, the
// target display and the clock — and nothing else. One SimulatedBench (sim/) implements all four;
// real drivers (cameras, StageLink) replace any of them. A run or a calibration never constructs a
// device: it is handed a Bench. Not owned (the bench's owner outlives the run).

#include "mtp/hw/BenchClock.h"
#include "mtp/hw/Camera.h"
#include "mtp/hw/StageDriver.h"
#include "mtp/hw/TargetSink.h"

namespace mtp {

/// The interfaces of one bench (null where a procedure does not need the device).
struct Bench {
  StageDriver* stage = nullptr;
  Camera* camera = nullptr;
  TargetSink* target = nullptr;
  BenchClock* clock = nullptr;
};

}  // namespace mtp
